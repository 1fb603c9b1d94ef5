// The plan tracker's feedback wrench (thesis 5.6 asks for replanning fast enough; between solutions the
// control loop corrects towards the plan's trajectory, docs/controller.md "Plan tracking").  Here because two
// sides use the same computation: the control loop's tracker (control/plan_tracking.h) applies it at 1 kHz,
// and the solver's delay compensation (rpc/delay_compensation.h) predicts the forces the loop will apply.
//   dF = m (Kp_p e_p + Kd_v e_v),      dT = Rz(psi) I_B (Kp_th e_th + Kd_th e_thdot),   e = x_target - x_hat
// on the NLP's simplified body model (3.4-3.6), distributed over the stance feet by damped least squares on
// [I ...; [r_i x] ...] df = [dF; dT], each foot's correction capped, then projected back into the friction
// pyramid and the normal-force bounds the NLP uses.  No allocation.
#pragma once

#include <Eigen/Dense>

#include <cstdint>

#include "rpc/rpc_problem.h"

namespace cheetah::rpc {

struct TrackingGains {
  Eigen::Vector3d kp_p = Eigen::Vector3d::Zero(), kd_v = Eigen::Vector3d::Zero();          // [1/s^2], [1/s]
  Eigen::Vector3d kp_theta = Eigen::Vector3d::Zero(), kd_rate = Eigen::Vector3d::Zero();   // [1/s^2], [1/s]
  double max_correction_N = 0.0;  // per foot, on the norm of df; 0 disables the tracker
  double damping = 1e-3;          // least-squares regularization (relative to the wrench map's scale)
  bool enabled() const { return max_correction_N > 0.0; }
  bool finite() const {
    return kp_p.allFinite() && kd_v.allFinite() && kp_theta.allFinite() && kd_rate.allFinite() &&
           std::isfinite(max_correction_N) && std::isfinite(damping);
  }
};

// Clamps a ground force into the friction pyramid |fx|,|fy| <= mu fz and f_z_min <= fz <= f_z_max.
Eigen::Vector3d project_to_pyramid(const Eigen::Vector3d& f, double mu, double f_z_min, double f_z_max);

// Adds the feedback towards x_target to f_W[i] of the feet with stance[i] set (contact points p_foot_W; states
// in the NLP's coordinates: p, roll-pitch-yaw, v, heading-frame rates).  Returns false, leaving f_W untouched,
// when the gains are off, a state is not finite or no foot is in stance.
bool add_tracking_feedback(const StateVec& x_target, const StateVec& x_hat, const RpcPhysics& physics,
                           const TrackingGains& gains, int num_legs, const uint8_t* stance,
                           const Eigen::Vector3d* p_foot_W, Eigen::Vector3d* f_W);

}  // namespace cheetah::rpc
