// The safety layer every run of the locomotion controller goes through (the robot's controller process,
// the in-process runner cheetah-run and the C API's cheetah_controller):
//  - nothing is stepped until the IMU and every leg have been heard once: until then the legs get passive
//    commands (zero gains) that still draw their replies;
//  - a leg silent (no fresh data from all its motors) for leg_silent_s -> damping for the whole robot;
//  - the IMU silent for imu_timeout_s -> damping;
//  - an orientation that is not a unit quaternion is handed on as a non-finite input (the controller's
//    bad-input path: damping);
//  - never a NaN out: a non-finite joint command becomes damping for that joint and is counted.
// A hold only forces the wanted mode to damping; as for every damping, the controller leaves it only on an
// explicit stand-up once the hold is gone.  The operator link (heartbeat, stop-and-stand) lives with the
// transport (apps/controller/operator_link.h) and feeds a plain OperatorInput in.  No allocation per tick.
#pragma once

#include <array>
#include <cstdint>
#include <memory>

#include "control/locomotion_controller.h"

namespace cheetah::control {

struct SafetyOptions {
  double leg_silent_s = 0.02;   // a leg without fresh data this long -> damping (must stay < 50 ms)
  double imu_timeout_s = 0.05;  // no fresh IMU sample this long -> damping
};

// Why the robot is held in damping (bits).
enum SafetyHold : uint32_t { kHoldNone = 0, kHoldLegSilent = 1, kHoldImuSilent = 2 };

// How fresh each data source is at this tick: measured by the transport (the CAN layer knows when each
// motor last replied) or derived from per-tick flags by FreshnessTracker.
struct SensorFreshness {
  bool imu_heard = false;             // an IMU sample has been seen at all
  double imu_age_s = 0.0;             // age of the IMU sample in `SensorInput`
  std::array<bool, 4> leg_heard{};    // every motor of the leg has answered at least once
  std::array<double, 4> leg_silent_s{};  // time since the leg last had all its motors fresh
};

// Freshness from per-tick "this sample is fresh" flags, on the controller's clock.
class FreshnessTracker {
 public:
  const SensorFreshness& update(double t, bool imu_fresh, const std::array<bool, 4>& leg_fresh);
  const SensorFreshness& freshness() const { return f_; }

 private:
  SensorFreshness f_;
  double t_imu_ = 0.0;
  std::array<double, 4> t_leg_{};
};

class SafeController {
 public:
  // As LocomotionController's constructor (the model must outlive this).
  SafeController(const RobotModel& model, const ControllerConfig& config, const rpc::RpcConfig& rpc_config,
                 std::unique_ptr<RpcScheduler> scheduler,
                 const SafetyOptions& options);

  // One tick at controller time in.t.  Always writes finite commands.  Returns false when the sensor input
  // could not be used (the tick went to damping; see controller().telemetry().message).
  bool step(const SensorInput& in, const SensorFreshness& fresh, const OperatorInput& cmd, JointCommands* out);

  bool started() const { return started_; }
  uint32_t holds() const { return holds_; }
  // Time of the last transition into a safety hold (controller clock), -1 when none.
  double hold_since_t() const { return hold_since_t_; }
  uint64_t nonfinite_outputs() const { return nonfinite_outputs_; }
  uint64_t bad_orientation_inputs() const { return bad_orientation_; }
  // The last notable event ("t=1.234 s: leg FL silent for 21 ms: damping"); "" when none yet.
  const char* event() const { return event_; }
  // The event once when it changed since the last call (for a log), else nullptr.
  const char* take_new_event();
  // An event of the caller's (e.g. the operator's heartbeat lost); it stands instead of this tick's mode
  // change message when noted before step().
  void note_event(double t, const char* what);

  const SafetyOptions& options() const { return opt_; }
  const LocomotionController& controller() const { return ctrl_; }
  LocomotionController& controller() { return ctrl_; }

 private:
  void set_event(double t, const char* what);

  SafetyOptions opt_;
  LocomotionController ctrl_;
  bool started_ = false;
  uint32_t holds_ = kHoldNone;
  double hold_since_t_ = -1.0;
  std::array<bool, 4> leg_silent_{};
  uint64_t nonfinite_outputs_ = 0, bad_orientation_ = 0;
  Mode last_mode_ = Mode::kPassive;
  char event_[160] = {0};
  bool event_new_ = false, noted_this_tick_ = false;
};

}  // namespace cheetah::control
