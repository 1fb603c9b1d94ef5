// One control tick of cheetah-ctrl without the I/O: IMU sample, joint data from CAN and the operator link
// in, joint commands out, through the library's safety layer (control/safety_core.h: leg silent or IMU
// silent -> damping, started only after all heard, never a NaN out) around the locomotion controller, with
// the process's own rule on top: operator heartbeat lost -> stop and stand (OperatorLink); e-stop ->
// damping.  All times are the controller's clock (the wall clock in real time, the simulator's in lockstep)
// except the operator's heartbeat (wall clock).
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>

#include "apps/controller/operator_link.h"
#include "apps/hw_bridge/actuator_path.h"
#include "control/locomotion_controller.h"
#include "control/safety_core.h"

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
using control::kHoldImuSilent;
using control::kHoldLegSilent;
using control::kHoldNone;

class ControlCore {
 public:
  ControlCore(const RobotModel& model, const control::ControllerConfig& config, const rpc::RpcConfig& rpc_config,
              std::unique_ptr<control::RpcScheduler> scheduler,
              const CoreOptions& options);

  void on_operator(const operator_command_t& m, double wall_s, double t) { link_.on_message(m, wall_s, t); }
  // One tick at controller time t; `imu_age_s` is how old the IMU sample is.  Always writes finite commands.
  void tick(double t, double wall_s, const ImuSample& imu, double imu_age_s, const LegsInput& legs,
            hw::JointCommands12* out);

  bool started() const { return safe_.started(); }
  uint32_t holds() const { return safe_.holds(); }
  const control::ControllerTelemetry& telemetry() const { return safe_.controller().telemetry(); }
  const control::LocomotionController& controller() const { return safe_.controller(); }
  control::LocomotionController& controller() { return safe_.controller(); }
  const control::SafeController& safety() const { return safe_; }
  const OperatorLink& operator_link() const { return link_; }
  // The last notable event ("leg FL silent for 21 ms: damping"), for the status; `take_new_event` returns
  // it once when it changed (for the log), else nullptr.
  std::string event() const { return safe_.event(); }
  const char* take_new_event() { return safe_.take_new_event(); }
  // Time of the last transition into a safety hold (controller clock), -1 when none.
  double hold_since_t() const { return safe_.hold_since_t(); }
  uint64_t nonfinite_outputs() const { return safe_.nonfinite_outputs(); }

 private:
  control::SafeController safe_;
  OperatorLink link_;
};

}  // namespace cheetah::ctrl_app
