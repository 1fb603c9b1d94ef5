// The data of one RPC solve (thesis chapter 3, Appendix B): what the real-time machinery hands the NLP and
// what the NLP hands back.  Pure data; no IPOPT in here.
//
// State per knot x = [p_W (3), Theta = roll, pitch, yaw (3), pdot_W (3), Thetadot (3)]  (12)
// Input per segment and leg: r_i (footstep vector from the CoM, world frame, 3) and f_i (ground reaction
// force on the robot, world frame, 3).
// Segment k runs from knot k to knot k+1 over dt[k]; knot 0 is the fixed (delay-compensated) initial state.
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <vector>

#include "rpc/solve_status.h"

namespace cheetah::rpc {

constexpr int kStateDim = 12;
using StateVec = Eigen::Matrix<double, kStateDim, 1>;

// Physical parameters of the controller's lumped model and of the constraints.
struct RpcPhysics {
  double mass = 9.0;                                           // [kg]
  Eigen::Matrix3d inertia_B = Eigen::Vector3d(0.07, 0.26, 0.242).asDiagonal().toDenseMatrix();
  // Per leg, the body-frame point the footstep reference and the kinematic limit centre on [m]: the abad
  // joint moved out by the abad link, i.e. where a vertical leg stands (make_builder_context).
  std::vector<Eigen::Vector3d> hip_B;
  double gravity = 9.81;                                       // [m/s^2]
  double mu = 0.5;                                             // friction coefficient the controller assumes
  double f_z_min = 1.0;                                        // minimum normal force in stance [N]
  double f_z_max = 150.0;                                      // maximum normal force [N]
  double tan_beta = 1.0;                                       // kinematic cone (3.19), applied horizontally
  double p_z_min = 0.12;                                       // lower bound on CoM height [m]
  double p_z_max = 0.45;                                       // upper bound on CoM height [m]
  double ground_z = 0.0;                                       // flat ground height estimate [m]
};

// Diagonal regularization weights W_k = diag(Q, R) (from config/rpc/*.yaml).
struct RpcWeights {
  StateVec Q = StateVec::Ones();
  Eigen::Vector3d R_foot = Eigen::Vector3d::Ones();   // on the world foot position p + r_i vs its reference
  Eigen::Vector3d R_force = Eigen::Vector3d::Constant(1e-4);  // on f_i vs its reference
};

struct RpcProblem {
  int num_legs = 4;
  std::vector<double> dt;                       // N segment durations [s] (adaptive segmentation, Alg. 1)
  std::vector<std::vector<uint8_t>> contact;    // [k][leg]: 1 = stance during segment k
  StateVec x0 = StateVec::Zero();               // initial state (fixed)
  std::vector<uint8_t> foot_planted;            // [leg]: in stance at k = 0, foot position fixed
  std::vector<Eigen::Vector3d> p_foot0_W;       // [leg]: current foot positions (world) [m]
  // Regularization references (heuristics, evaluated at the start of the solve):
  std::vector<StateVec> x_ref;                  // [k = 1..N] desired state at knot k (index k-1)
  std::vector<std::vector<Eigen::Vector3d>> p_foot_ref_W;  // [k][leg]: reference foot position in segment k
  std::vector<std::vector<Eigen::Vector3d>> f_ref_W;       // [k][leg]: reference force in segment k
  RpcWeights weights;
  RpcPhysics physics;

  int num_segments() const { return static_cast<int>(dt.size()); }
};

// The solver's outcome (solve_status.h) with IPOPT's ApplicationReturnStatus as the detail.
struct RpcSolution {
  SolveStatus status = SolveStatus::kNotSolved;
  int ipopt_status = kNoIpoptStatus;
  int iterations = 0;
  double cost = 0.0;
  double solve_time_s = 0.0;
  std::vector<StateVec> x;                      // [k = 0..N] knots (x[0] = x0)
  std::vector<std::vector<Eigen::Vector3d>> r_W;   // [k][leg]
  std::vector<std::vector<Eigen::Vector3d>> f_W;   // [k][leg]
  bool ok() const { return solve_usable(status); }
};

}  // namespace cheetah::rpc
