// One in-process closed-loop experiment (DESIGN §3): the controller, the ODE simulator and the actuator path
// (the leg-board firmware over in-memory CAN, or ideal actuators) in one loop, faster than real time, with
// simulated RPC latency.  Used by cheetah-run and by the closed-loop tests.
#pragma once

#include <functional>
#include <string>

#include "apps/run/run_metrics.h"
#include "apps/run/run_options.h"

namespace cheetah::run {

// Per-tick trace record for plots (written as CSV when RunOptions::trace is set).
struct TraceRow {
  double t;
  Eigen::Vector3d p_W, v_W, rpy;
  double yaw_rate;
  Eigen::Vector2d v_cmd;
  double yaw_rate_cmd;
  std::array<Eigen::Vector3d, 4> f_cmd_W;
  std::array<bool, 4> stance;
  int mode;
  bool fallback;
  double solve_ms;   // > 0 on ticks where a new plan arrived
  Eigen::Vector3d p_est_W, v_est_W, rpy_est;  // the controller's own estimate
  std::array<bool, 4> contact_true{};          // simulator truth per foot
  std::array<Eigen::Vector3d, 4> foot_W{};    // foot sphere centre, world [m]
  std::array<Eigen::Vector3d, 4> f_true_W{};  // contact force on the foot, world [N]
  // The adaptation's parameters in force (control/heuristic_adaptation.h; the file's when a law is off).
  double pitch_a1 = 0.0, pitch_a0 = 0.0;
  Eigen::Vector2d step_a1 = Eigen::Vector2d::Zero(), step_a0 = Eigen::Vector2d::Zero();
  // Per leg, the horizontal landing error of its latest touchdown against the footstep calculated without the
  // learned shift (step_error_mean_m's samples) [m]; NaN before its first touchdown.  Held between touchdowns,
  // so a decimated trace still shows every landing.
  std::array<double, 4> step_error{};
};

struct ExperimentResult {
  RunMetrics::Summary summary;
  std::string error;   // non-empty: the run could not be carried out (bad file, diverged simulation)
};

// Runs the experiment.  `on_tick` (optional) sees every trace row.
ExperimentResult run_experiment(const RunOptions& opt, const std::function<void(const TraceRow&)>& on_tick = {});

}  // namespace cheetah::run
