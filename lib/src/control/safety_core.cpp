// The safety layer around the locomotion controller (see safety_core.h).
#include "control/safety_core.h"

#include <cmath>
#include <cstdio>
#include <cstring>

namespace cheetah::control {
namespace {

const char* const kLegNames[4] = {"FR", "FL", "BR", "BL"};

}  // namespace

const SensorFreshness& FreshnessTracker::update(double t, bool imu_fresh, const std::array<bool, 4>& leg_fresh) {
  if (imu_fresh) {
    f_.imu_heard = true;
    t_imu_ = t;
  }
  f_.imu_age_s = f_.imu_heard ? t - t_imu_ : 0.0;
  for (int l = 0; l < 4; ++l) {
    if (leg_fresh[l]) {
      f_.leg_heard[l] = true;
      t_leg_[l] = t;
    }
    f_.leg_silent_s[l] = f_.leg_heard[l] ? t - t_leg_[l] : 0.0;
  }
  return f_;
}

SafeController::SafeController(const RobotModel& model, const ControllerConfig& config,
                               const rpc::RpcConfig& rpc_config,
                               std::unique_ptr<RpcScheduler> scheduler, const SafetyOptions& options)
    : opt_(options), ctrl_(model, config, rpc_config, std::move(scheduler)) {}

void SafeController::set_event(double t, const char* what) {
  std::snprintf(event_, sizeof event_, "t=%.3f s: %s", t, what);
  event_new_ = true;
}

void SafeController::note_event(double t, const char* what) {
  set_event(t, what);
  noted_this_tick_ = true;
}

const char* SafeController::take_new_event() {
  if (!event_new_) return nullptr;
  event_new_ = false;
  return event_;
}

bool SafeController::step(const SensorInput& in_raw, const SensorFreshness& fresh, const OperatorInput& cmd_in,
                          JointCommands* out) {
  const bool noted = noted_this_tick_;
  noted_this_tick_ = false;
  const double t = in_raw.t;
  if (!started_) {
    bool all = fresh.imu_heard;
    for (bool h : fresh.leg_heard) all = all && h;
    *out = JointCommands{};  // passive: zero gains, the replies still come
    if (!all) return true;
    started_ = true;
  }

  // Safety holds.
  OperatorInput cmd = cmd_in;
  uint32_t holds = kHoldNone;
  char buf[96];
  for (int l = 0; l < 4; ++l) {
    const bool silent = fresh.leg_silent_s[l] > opt_.leg_silent_s;
    if (silent && !leg_silent_[l]) {
      std::snprintf(buf, sizeof buf, "leg %s silent for %.0f ms: damping", kLegNames[l], fresh.leg_silent_s[l] * 1e3);
      set_event(t, buf);
    } else if (!silent && leg_silent_[l]) {
      std::snprintf(buf, sizeof buf, "leg %s answering again (stand up to resume)", kLegNames[l]);
      set_event(t, buf);
    }
    leg_silent_[l] = silent;
    if (silent) holds |= kHoldLegSilent;
  }
  if (fresh.imu_age_s > opt_.imu_timeout_s) {
    if (!(holds_ & kHoldImuSilent)) set_event(t, "IMU silent: damping");
    holds |= kHoldImuSilent;
  }
  if (holds != kHoldNone && holds_ == kHoldNone) hold_since_t_ = t;
  holds_ = holds;
  if (holds != kHoldNone) cmd.mode = Mode::kDamping;

  // An orientation that is not (nearly) a unit quaternion cannot be normalised safely: it goes on as
  // non-finite, which the controller answers with damping like any other unusable input.
  const SensorInput* in = &in_raw;
  SensorInput scrubbed;
  const double qn = in_raw.quat_WB.coeffs().norm();
  if (std::isfinite(qn) && std::abs(qn - 1.0) > 0.1) {
    ++bad_orientation_;
    scrubbed = in_raw;
    scrubbed.quat_WB.coeffs().setConstant(std::nan(""));
    in = &scrubbed;
  }
  const bool ok = ctrl_.step(*in, cmd, out) && in == &in_raw;

  const ControllerTelemetry& tel = ctrl_.telemetry();
  if (tel.mode != last_mode_) {
    if (holds == kHoldNone && !noted) {
      std::snprintf(buf, sizeof buf, "mode %s%s", mode_name(tel.mode),
                    cmd.estop && tel.mode == Mode::kDamping ? " (e-stop)" : "");
      set_event(t, buf);
    }
    last_mode_ = tel.mode;
  }

  // Never a NaN out (the controller promises it; this keeps the promise at the boundary).
  for (int k = 0; k < 12; ++k) {
    const bool bad = !std::isfinite(out->q_des[k]) || !std::isfinite(out->qd_des[k]) || !std::isfinite(out->kp[k]) ||
                     !std::isfinite(out->kd[k]) || !std::isfinite(out->tau_ff[k]);
    if (bad) {
      ++nonfinite_outputs_;
      out->q_des[k] = std::isfinite(in_raw.q[k]) ? in_raw.q[k] : 0.0;
      out->qd_des[k] = out->kp[k] = out->tau_ff[k] = 0.0;
      out->kd[k] = ctrl_.config().damping_kd;
    }
  }
  return ok;
}

}  // namespace cheetah::control
