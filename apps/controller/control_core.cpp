// One control tick with the process's safety rules (see control_core.h).
#include "apps/controller/control_core.h"

#include <cmath>
#include <cstdio>

#include "apps/hw_bridge/actuator_config.h"

namespace cheetah::ctrl_app {

ControlCore::ControlCore(const RobotModel& model, const control::ControllerConfig& config,
                         const rpc::RpcConfig& rpc_config,
                         std::unique_ptr<control::RpcScheduler> scheduler, const CoreOptions& options)
    : model_(model),
      opt_(options),
      ctrl_(model, config, rpc_config, std::move(scheduler)),
      link_(options.heartbeat_timeout_s) {}

void ControlCore::set_event(double t, const std::string& what) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "t=%.3f s: ", t);
  event_ = buf + what;
  event_new_ = true;
}

const char* ControlCore::take_new_event() {
  if (!event_new_) return nullptr;
  event_new_ = false;
  return event_.c_str();
}

void ControlCore::tick(double t, double wall_s, const ImuSample& imu, double imu_age_s, const LegsInput& legs,
                       hw::JointCommands12* out) {
  control::OperatorInput cmd = link_.input(wall_s, t);
  if (link_.loss_just_detected()) set_event(t, "operator heartbeat lost for 0.5 s: stop and stand");

  if (!started_) {
    bool all = imu.have;
    for (bool a : legs.ever_answered) all = all && a;
    *out = hw::JointCommands12{};  // passive: zero gains, the replies still come
    if (!all) return;
    started_ = true;
  }

  // Safety holds.
  uint32_t holds = kHoldNone;
  for (int l = 0; l < 4; ++l) {
    const bool silent = legs.silent_s[l] > opt_.leg_silent_s;
    if (silent && !leg_silent_[l]) {
      char buf[96];
      std::snprintf(buf, sizeof buf, "leg %s silent for %.0f ms: damping", hw::leg_name(l), legs.silent_s[l] * 1e3);
      set_event(t, buf);
    } else if (!silent && leg_silent_[l]) {
      set_event(t, std::string("leg ") + hw::leg_name(l) + " answering again (stand up to resume)");
    }
    leg_silent_[l] = silent;
    if (silent) holds |= kHoldLegSilent;
  }
  if (imu_age_s > opt_.imu_timeout_s) {
    if (!(holds_ & kHoldImuSilent)) set_event(t, "IMU silent: damping");
    holds |= kHoldImuSilent;
  }
  if (holds != kHoldNone && holds_ == kHoldNone) hold_since_t_ = t;
  holds_ = holds;
  if (holds != kHoldNone) cmd.mode = control::Mode::kDamping;

  control::SensorInput in;
  in.t = t;
  in.accel_B = imu.accel_B;
  in.gyro_B = imu.gyro_B;
  in.quat_WB = imu.quat_WB;
  in.q = legs.joints.q;
  in.qd = legs.joints.qd;
  in.tau = legs.joints.tau;
  in.leg_valid = legs.joints.valid;
  control::JointCommands jc;
  ctrl_.step(in, cmd, &jc);

  const control::ControllerTelemetry& tel = ctrl_.telemetry();
  if (tel.mode != last_mode_) {
    if (holds == kHoldNone && !link_.loss_just_detected())
      set_event(t, std::string("mode ") + control::mode_name(tel.mode) +
                       (cmd.estop && tel.mode == control::Mode::kDamping ? " (e-stop)" : ""));
    last_mode_ = tel.mode;
  }

  // Never a NaN on the bus (the controller promises it; this keeps the promise at the process boundary).
  for (int k = 0; k < 12; ++k) {
    double* v[5] = {&jc.q_des[k], &jc.qd_des[k], &jc.kp[k], &jc.kd[k], &jc.tau_ff[k]};
    bool bad = false;
    for (double* p : v) bad |= !std::isfinite(*p);
    if (bad) {
      ++nonfinite_outputs_;
      jc.q_des[k] = std::isfinite(in.q[k]) ? in.q[k] : 0.0;
      jc.qd_des[k] = jc.kp[k] = jc.tau_ff[k] = 0.0;
      jc.kd[k] = ctrl_.config().damping_kd;
    }
  }
  out->q_des = jc.q_des;
  out->qd_des = jc.qd_des;
  out->kp = jc.kp;
  out->kd = jc.kd;
  out->tau_ff = jc.tau_ff;
}

}  // namespace cheetah::ctrl_app
