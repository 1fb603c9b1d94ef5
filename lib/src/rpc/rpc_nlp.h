// The RPC nonlinear program of thesis §3.2-3.4 / Appendix B as plain arrays: variable and constraint layout
// with integer offsets, values, the exact sparse constraint Jacobian and the exact lower-triangle Hessian of
// the Lagrangian.  No IPOPT in here (ipopt_adapter.h wraps it); Eigen only.
//
// Variables (n = N (12 + 6 F) + 12), block k = 0..N-1 is chi_k = [x_k (12), r_1 f_1 ... r_F f_F (6 F)], then
// x_N.  x = [p_W, Theta (roll, pitch, yaw), pdot_W, Thetadot].  r_i: foot vector from the CoM (world),
// f_i: ground reaction force on the robot (world).
//
// Cost (references evaluated once at the start of the solve, i.e. H_chi does not depend on chi):
//   J = sum_{k=1..N} (x_k - x_ref_k)^T Q (x_k - x_ref_k)
//     + sum_{k=0..N-1} sum_i (p_k + r_ik - p_foot_ref_ik)^T R_foot (.) + (f_ik - f_ref_ik)^T R_force (.)
// The footstep term is on the world foot position p + r (the reference is carried in the world frame through
// stance, so a planted foot stays put while the body moves on).
//
// Constraints, per segment k (rows in this order):
//   dynamics (3.17), 12 rows:  x_{k+1} - A(dt_k) x_k - B(dt_k) h(x_k, u_k, s_k) - d(dt_k) = 0, with
//       translational input  sum_i s_i f_i / m  and angular  I_B^-1 R_z(psi_k)^T sum_i s_i (r_i x f_i);
//   per leg i in stance at k:
//     ground (3.18): p_z,k + r_z,ik = ground_z           (left out at k = 0 for a planted foot: constant row)
//     kinematic (3.19), horizontal and squared:
//         |P_xy (r_ik - R_z(psi_k) r_hip,i)|^2 - (p_z,k tan beta)^2 <= 0   (left out at k = 0 if planted)
//     friction pyramid (3.22): f_x - mu f_z <= 0, f_x + mu f_z >= 0, same for y
//     no slip (3.20), if also in stance at k+1: (p + r)_{k+1} - (p + r)_k = 0 in x and y; the z component is
//         implied by the ground rows at k and k+1 (keeping it would make the Jacobian rank deficient)
//   positive normal force (3.21) and the force limits are variable bounds f_z in [f_z_min, f_z_max].
// Fixed through bounds: x_0, r_i0 of feet planted at k = 0 (r = p_foot0 - p_0), forces of swing legs (0).
// Eliminated: r of a swing leg enters no constraint, so its optimum makes its footstep term zero
// (r = p_foot_ref - p_k); the variable is fixed, the term left out, and unpack() reports that optimum.  The
// optimal cost is the one of the full formulation (scripts/rpc_casadi.py keeps the full one and agrees).
#pragma once

#include <string>
#include <vector>

#include "rpc/rpc_problem.h"

namespace cheetah::rpc {

// Variable bounds (3.23) that RpcPhysics does not carry.  Written into instance files so that every
// formulation of the NLP uses the same numbers.
struct RpcNlpLimits {
  double roll_pitch_max = 1.5707963267948966;  // |roll|, |pitch| < pi/2 (thesis §3.4)
  double vel_max = 10.0;                       // |pdot| [m/s]
  double omega_max = 20.0;                     // |Thetadot| [rad/s]
  double r_max = 1.0;                          // |r_i| per component [m]
};

class RpcNlp {
 public:
  RpcNlp(int num_legs, int max_segments);

  // Validates `problem` and lays out variables, rows and sparsity for its contact schedule.  Allocates only
  // the first time a size is seen (storage is reserved for max_segments).  Returns false with a message on
  // bad input (sizes, NaN, non-positive dt, ...).  The problem must outlive the evaluations.
  bool configure(const RpcProblem& problem, std::string* error);
  void set_limits(const RpcNlpLimits& limits) { limits_ = limits; }
  const RpcNlpLimits& limits() const { return limits_; }

  int num_legs() const { return num_legs_; }
  int num_segments() const { return N_; }
  int n() const { return n_; }
  int m() const { return m_; }
  int nnz_jacobian() const { return nnz_jac_; }
  int nnz_hessian() const { return nnz_hess_; }

  // Variable offsets.
  int block() const { return 12 + 6 * num_legs_; }
  int ix(int k, int j) const { return k * block() + j; }                    // k = 0..N
  int ir(int k, int leg, int j) const { return k * block() + 12 + 6 * leg + j; }
  int iff(int k, int leg, int j) const { return k * block() + 15 + 6 * leg + j; }

  void bounds(double* x_l, double* x_u, double* g_l, double* g_u) const;
  // The problem's references as a point (x_k = x_ref, r = p_foot_ref - p_ref, f = f_ref in stance, 0 in
  // swing), clipped into the bounds; x_0 and fixed variables at their values.
  void reference_point(double* x) const;
  // Packs a solution (same N and legs) into x; fixed variables are reset to their fixed values.
  bool pack(const RpcSolution& s, double* x) const;
  void unpack(const double* x, RpcSolution* out) const;

  double objective(const double* x) const;
  void gradient(const double* x, double* grad) const;
  void constraints(const double* x, double* g) const;
  void jacobian_structure(int* irow, int* jcol) const { jacobian_impl(nullptr, irow, jcol, nullptr); }
  void jacobian_values(const double* x, double* values) const { jacobian_impl(x, nullptr, nullptr, values); }
  void hessian_structure(int* irow, int* jcol) const {
    hessian_impl(nullptr, 0.0, nullptr, irow, jcol, nullptr);
  }
  // Lower triangle (row >= col) of obj_factor * grad^2 J + sum_j lambda_j grad^2 g_j.
  void hessian_values(const double* x, double obj_factor, const double* lambda, double* values) const {
    hessian_impl(x, obj_factor, lambda, nullptr, nullptr, values);
  }

 private:
  struct LegRows {
    int ground = -1;    // row of (3.18), -1 when absent
    int kin = -1;       // row of (3.19)
    int friction = -1;  // first of 4 rows
    int noslip = -1;    // first of 2 rows linking k and k+1
  };
  bool stance(int k, int leg) const { return problem_->contact[k][leg] != 0; }
  bool fixed_foot(int k, int leg) const { return k == 0 && problem_->foot_planted[leg] != 0; }
  // r of a swing leg appears in no constraint: its optimum is p_foot_ref - p_k exactly, so it is fixed (to 0)
  // and its zero footstep term left out; unpack() reports the optimum.
  bool swing_r(int k, int leg) const { return !stance(k, leg) && !fixed_foot(k, leg); }
  const LegRows& rows(int k, int leg) const { return leg_rows_[k * num_legs_ + leg]; }
  // Torque of segment k's stance forces about the CoM, world axes: sum (r_i - lever_shift_k) x f_i.
  Eigen::Vector3d segment_torque_W(const double* x, int k) const;
  int jacobian_impl(const double* x, int* irow, int* jcol, double* values) const;
  int hessian_impl(const double* x, double obj_factor, const double* lambda, int* irow, int* jcol,
                    double* values) const;

  int num_legs_;
  int max_segments_;
  const RpcProblem* problem_ = nullptr;
  RpcNlpLimits limits_;
  Eigen::Matrix3d inertia_inv_B_ = Eigen::Matrix3d::Identity();
  int N_ = 0, n_ = 0, m_ = 0, nnz_jac_ = 0, nnz_hess_ = 0;
  std::vector<LegRows> leg_rows_;   // [k * num_legs + leg]
  std::vector<int> dyn_row_;        // [k]: first dynamics row of segment k
  std::vector<uint8_t> any_stance_; // [k]
  std::vector<Eigen::Vector3d> lever_shift_;  // [k]: (dt/2) pdot_xy, subtracted from r in the torque
  // Bounds of the configured problem, filled by pack() / reference_point() (reserved at construction, so
  // a solve allocates nothing here).
  mutable std::vector<double> scratch_xl_, scratch_xu_, scratch_gl_, scratch_gu_;
};

}  // namespace cheetah::rpc
