// Parameters of the locomotion controller (config/controller/<robot>.yaml): one set of gains for every gait
// and every experiment, as in the thesis.  Immutable after load.
#pragma once

#include <string>

#include "control/heuristic_adaptation.h"
#include "control/plan_tracking.h"
#include "estimation/state_estimator.h"

namespace cheetah::control {

// The plan-tracking gains of config/controller/mini_cheetah.yaml (PlanTrackingGains{} is the tracker off).
PlanTrackingGains shipped_tracking_gains();

// The initializers are the values of config/controller/mini_cheetah.yaml, where every gain is required
// (test/config checks that they agree).
struct ControllerConfig {
  // Stand-up: joint-space interpolation from the configuration at entry to the stance over this time.
  double stand_up_time_s = 1.0;
  double stand_up_handover_tilt_rad = 0.0873;  // a tilt past this ends the stand-up early (5 deg)
  double stand_up_kp = 40.0, stand_up_kd = 1.0;     // joint gains during stand-up [N m/rad, N m s/rad]
  // Damping (safe stop): zero stiffness, joint damping only.
  double damping_kd = 2.0;
  // Stance legs: tau = J^T (-R^T f) plus this joint damping.
  double stance_kd = 0.3;
  // Swing legs: joint-level impedance to the swing trajectory's IK (the motor boards' PD) plus
  // operational-space feed-forward.
  double swing_kp = 25.0, swing_kd = 0.8;
  double swing_height_m = 0.07;
  // Cartesian swing feedback at the control rate (2.21, 2.23): natural frequency and damping ratio of the
  // foot; 0 leaves the feedback to the joint impedance above.
  double swing_omega = 0.0, swing_zeta = 0.8;
  // Late contact (thesis Fig. 2-9): a foot scheduled in stance that has not found the ground reaches down
  // for it at this speed, at most this far below where it was when the contact was declared late.
  double seek_speed_mps = 2.0, seek_depth_m = 0.12;
  // A swing footstep stays at least this far outboard of its partner's foot (the leg across the body at the
  // same hip x), measured along the body's lateral axis: left and right legs never cross (0: no bound).
  double min_foot_gap_m = 0.0;
  // Feedback on the plan's trajectory between RPC solutions (control/plan_tracking.h).
  PlanTrackingGains tracking = shipped_tracking_gains();
  // Position hold at a zero command (rpc::RpcCommand::hold_position): the anchor follows the body when it is
  // farther than this; 0 disables the hold.
  double hold_radius_m = 0.1;
  double hold_leak_s = 2.0;  // and creeps towards it with this time constant (0: it does not)
  double hold_max_speed_mps = 0.3;  // no hold while the CoM is faster than this
  // Command handling.
  double max_accel_mps2 = 1.0;        // ramp of the commanded velocity
  double max_yaw_accel_rps2 = 4.0;
  double max_speed_mps = 3.5;         // commands beyond are clamped
  double max_yaw_rate_rps = 4.5;
  // Gait period adaptation (thesis 2.27): while moving, T_P = 2 h tan(alpha_max) / |v + psi_dot x r| +
  // T_swing for the ramped command, at most the gait's own period and at least period_min: at speed the
  // stance shortens so that a foot's travel under the hip stays within the leg angle alpha_max.
  bool period_adaptation = false;
  double alpha_max_rad = 0.45;
  double period_min_s = 0.25;
  // Model-parameter adaptation (thesis 4.33-4.34, control/heuristic_adaptation.h): which laws run (none in
  // the shipped files) and their gains and limits.
  AdaptationConfig adaptation;
  // Safety.
  double leg_timeout_s = 0.02;        // a leg without fresh data this long -> damping
  double max_tilt_rad = 1.0;          // beyond: damping (fallen)
  // The state estimator (optional `estimator:` section; absent: the compiled-in defaults).
  StateEstimatorParams estimator;
  // Files the controller loads at create time: in the file relative to the controller file's folder; here
  // resolved (relative to the current folder, or absolute).  Empty when the config was not read from a file.
  std::string rpc_config;
  std::string heuristics;
};

// Loads a controller file; ModelError naming the file, the line and the key on a missing, unknown or bad value.
ControllerConfig load_controller_config(const std::string& path);
ControllerConfig parse_controller_config(const std::string& yaml_text, const std::string& origin);

}  // namespace cheetah::control
