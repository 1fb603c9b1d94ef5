// One control tick of cheetah-ctrl: the operator link, then the library's safety layer (see control_core.h).
#include "apps/controller/control_core.h"

namespace cheetah::ctrl_app {

ControlCore::ControlCore(const RobotModel& model, const control::ControllerConfig& config,
                         const rpc::RpcConfig& rpc_config,
                         std::unique_ptr<control::RpcScheduler> scheduler, const CoreOptions& options)
    : safe_(model, config, rpc_config, std::move(scheduler),
            control::SafetyOptions{options.leg_silent_s, options.imu_timeout_s}),
      link_(options.heartbeat_timeout_s) {}

void ControlCore::tick(double t, double wall_s, const ImuSample& imu, double imu_age_s, const LegsInput& legs,
                       hw::JointCommands12* out) {
  const control::OperatorInput cmd = link_.input(wall_s, t);
  if (link_.loss_just_detected()) safe_.note_event(t, "operator heartbeat lost for 0.5 s: stop and stand");

  control::SensorFreshness fresh;
  fresh.imu_heard = imu.have;
  fresh.imu_age_s = imu_age_s;
  fresh.leg_heard = legs.ever_answered;
  fresh.leg_silent_s = legs.silent_s;

  control::SensorInput in;
  in.t = t;
  in.accel_B = imu.accel_B;
  in.gyro_B = imu.gyro_B;
  in.quat_WB = imu.quat_WB;
  in.q = legs.joints.q;
  in.qd = legs.joints.qd;
  in.tau = legs.joints.tau;
  in.leg_valid = legs.joints.valid;
  safe_.step(in, fresh, cmd, out);
}

}  // namespace cheetah::ctrl_app
