// One control tick of cheetah-ctrl without the I/O: IMU sample, joint data from CAN and the operator link
// in, joint commands out, through the locomotion controller (lib/src/control) with the process's safety
// rules on top:
//  - a leg silent (no fresh reply from all three motors) for leg_silent_s -> damping for the whole robot;
//  - the IMU silent for imu_timeout_s -> damping;
//  - operator heartbeat lost -> stop and stand (OperatorLink); e-stop -> damping;
//  - never a NaN: any non-finite output goes to damping for that joint and is counted.
// Until the IMU and every leg have been heard once the controller is not stepped and the legs get passive
// commands (zero gains) that still draw their replies.  All times are the controller's clock (the wall
// clock in real time, the simulator's in lockstep) except the operator's heartbeat (wall clock).
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>

#include "apps/controller/operator_link.h"
#include "apps/hw_bridge/actuator_path.h"
#include "control/locomotion_controller.h"

namespace cheetah::ctrl_app {

struct CoreOptions {
  double leg_silent_s = 0.02;        // a leg without fresh data this long -> damping (must stay < 50 ms)
  double imu_timeout_s = 0.05;       // no IMU sample this long -> damping
  double heartbeat_timeout_s = 0.5;  // operator
};

struct ImuSample {
  bool have = false;
  int64_t utime = 0;
  Eigen::Vector3d accel_B = Eigen::Vector3d(0, 0, 9.81);
  Eigen::Vector3d gyro_B = Eigen::Vector3d::Zero();
  Eigen::Quaterniond quat_WB = Eigen::Quaterniond::Identity();
};

struct LegsInput {
  hw::JointData12 joints;                // latest replies
  std::array<double, 4> silent_s{};      // time since each leg last had all motors fresh
  std::array<bool, 4> ever_answered{};
};

// Why the core holds the robot in damping (bit set), for the status and tests.
enum SafetyHold : uint32_t { kHoldNone = 0, kHoldLegSilent = 1, kHoldImuSilent = 2 };

class ControlCore {
 public:
  ControlCore(const RobotModel& model, const control::ControllerConfig& config, const rpc::RpcConfig& rpc_config,
              std::unique_ptr<control::RpcScheduler> scheduler,
              const CoreOptions& options);

  void on_operator(const operator_command_t& m, double wall_s, double t) { link_.on_message(m, wall_s, t); }
  // One tick at controller time t; `imu_age_s` is how old the IMU sample is.  Always writes finite commands.
  void tick(double t, double wall_s, const ImuSample& imu, double imu_age_s, const LegsInput& legs,
            hw::JointCommands12* out);

  bool started() const { return started_; }
  uint32_t holds() const { return holds_; }
  const control::ControllerTelemetry& telemetry() const { return ctrl_.telemetry(); }
  const control::LocomotionController& controller() const { return ctrl_; }
  control::LocomotionController& controller() { return ctrl_; }
  const OperatorLink& operator_link() const { return link_; }
  // The last notable event ("leg FL silent for 21 ms: damping"), for the status; `take_new_event` returns
  // it once when it changed (for the log), else nullptr.
  const std::string& event() const { return event_; }
  const char* take_new_event();
  // Time of the last transition into a safety hold (controller clock), -1 when none.
  double hold_since_t() const { return hold_since_t_; }
  uint64_t nonfinite_outputs() const { return nonfinite_outputs_; }

 private:
  void set_event(double t, const std::string& what);

  const RobotModel& model_;
  CoreOptions opt_;
  control::LocomotionController ctrl_;
  OperatorLink link_;
  bool started_ = false;
  uint32_t holds_ = kHoldNone;
  double hold_since_t_ = -1.0;
  std::string event_;
  bool event_new_ = false;
  std::array<bool, 4> leg_silent_{};
  uint64_t nonfinite_outputs_ = 0;
  control::Mode last_mode_ = control::Mode::kPassive;
};

}  // namespace cheetah::ctrl_app
