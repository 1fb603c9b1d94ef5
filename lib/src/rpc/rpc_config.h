// Parameters of the RPC real-time machinery and of the NLP's regularization weights and constraints
// (config/rpc/rpc.yaml).  Immutable after load.  Every key is required in the file; the initializers below are
// the values of config/rpc/rpc.yaml (for code that builds a config without a file; test/config checks them).
#pragma once

#include <array>
#include <string>

#include "rpc/rpc_problem.h"

namespace cheetah::rpc {

// The weights of config/rpc/rpc.yaml.
RpcWeights shipped_rpc_weights();

struct RpcConfig {
  // Horizon (Algorithm 1).
  double dt_nominal_s = 0.05;
  int num_segments = 10;
  // The state reference's horizontal velocity goes from the current velocity to the command with this time
  // constant (0: the command from the first segment on).  See velocity_blended_reference().
  double velocity_tau_s = 0.2;
  double velocity_deadband_mps = 0.2;  // ... for the part of the velocity error beyond this (normal tracking
                                       // errors keep the command as the reference)
  // Weights W_k = diag(Q, R) (3.15).
  RpcWeights weights = shipped_rpc_weights();
  // Constraint parameters (the robot's mass, inertia and hips come from its model file).
  double mu = 0.5, f_z_min = 1.0, f_z_max = 200.0, tan_beta = 1.0, p_z_min = 0.12, p_z_max = 0.45;
  // Solver limits.
  int max_iterations = 100;
  double max_cpu_time_s = 0.05;   // IPOPT's own limit
  double max_solve_time_s = 0.05; // wall time after which a solution is dropped and the heuristics carry on
  double tol = 1e-6;
  // IPOPT's KKT solver: "ldl" (our sparse LDL^T, rpc/kkt_ma27.h) or "mumps" (Debian's IPOPT default).
  std::string linear_solver = "ldl";
  // Prediction delay compensation (5.1-5.3): first-order filter on the measured solve time.
  double solve_time_filter_alpha = 0.2;  // weight of the newest measurement
  double solve_time_initial_s = 0.01;
  // Asynchronous solution filter: first-order smoothing time constants across solutions.
  double force_smoothing_tau_s = 0.01;
  double footstep_smoothing_tau_s = 0.02;
  // Stand <-> trot switch (push recovery, 6.3.3).
  double step_trigger_speed_mps = 0.3;   // horizontal CoM speed that makes a standing robot step
  double step_trigger_tilt_rad = 0.25;   // roll or pitch magnitude that makes it step
  double settle_speed_mps = 0.1;         // back to stand when slower than this ...
  double settle_tilt_rad = 0.08;         // ... and flatter than this ...
  double settle_time_s = 0.5;            // ... for this long
  std::string recovery_gait = "trot";
  // Period of the recovery gait [s]; 0: the gait's own (Table 6.1).  Shorter steps catch a push sooner: the
  // first pair of feet lands one swing time after the push, while the CoM runs away at the push speed.
  double recovery_period_s = 0.3;
};

// The weight blocks of an RPC file's `weights:` map, in the order of W_k = diag(Q, R): Q_p, Q_theta, Q_pdot,
// Q_thetadot (the 12 state weights), R_foot, R_force.  Each is 3 values, each in [0, kMaxRpcWeight].
extern const std::array<const char*, 6> kRpcWeightNames;
constexpr double kMaxRpcWeight = 1e8;
// The 3 weights of block `name` (one of kRpcWeightNames); throws ModelError on an unknown name.
Eigen::Vector3d rpc_weight(const RpcWeights& w, const std::string& name);
// Sets block `name` to v; throws ModelError on an unknown name or a value outside [0, kMaxRpcWeight] (or not
// finite), naming it.  The loader and every override (cheetah-run --weight, the gain tuner) go through this.
void set_rpc_weight(RpcWeights* w, const std::string& name, const Eigen::Vector3d& v);

// Loads config/rpc/rpc.yaml.  Throws ModelError naming the file and the key on any missing or bad value.
RpcConfig load_rpc_config(const std::string& path);
RpcConfig parse_rpc_config(const std::string& yaml_text, const std::string& origin);

}  // namespace cheetah::rpc
