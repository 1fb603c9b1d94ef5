// Host side of one leg's CAN bus (see leg_can_driver.h).
#include "apps/hw_bridge/leg_can_driver.h"

#include <cmath>
#include <stdexcept>

namespace cheetah::hw {

std::array<mc_ranges, kMotorsPerLeg> LegCanConfig::default_ranges() {
  std::array<mc_ranges, kMotorsPerLeg> r;
  for (mc_ranges& m : r) mc_ranges_for_firmware(MC_FIRMWARE_V2, &m);
  return r;
}

LegCanDriver::LegCanDriver(can_transport* bus, const LegCanConfig& config) : bus_(bus), cfg_(config) {
  if (bus_ == nullptr) throw std::invalid_argument("LegCanDriver: bus is required");
  for (const mc_ranges& r : cfg_.ranges)
    if (!(r.p_max > r.p_min && r.v_max > r.v_min && r.kp_max > r.kp_min && r.kd_max > r.kd_min && r.t_max > r.t_min))
      throw std::invalid_argument("LegCanDriver: every range needs min < max");
  for (double r : cfg_.output_ratio)
    if (!(r > 0.0) || !std::isfinite(r)) throw std::invalid_argument("LegCanDriver: output_ratio must be > 0");
  for (double s : cfg_.sign)
    if (s != 1.0 && s != -1.0) throw std::invalid_argument("LegCanDriver: sign must be 1 or -1");
  for (double o : cfg_.zero_offset_rad)
    if (!std::isfinite(o)) throw std::invalid_argument("LegCanDriver: zero_offset_rad must be finite");
  if (!(cfg_.reply_timeout_s > 0.0) || !(cfg_.stale_after_s > 0.0))
    throw std::invalid_argument("LegCanDriver: reply_timeout_s and stale_after_s must be > 0");
}

mc_command LegCanDriver::to_frame(int j, const JointCommand& c) const {
  const double r = cfg_.output_ratio[j], s = cfg_.sign[j];
  const double gain_scale = cfg_.gains == GainConvention::kJoint ? 1.0 / (r * r) : 1.0;
  mc_command m;
  m.p_des = static_cast<float>(s * r * c.q_des + cfg_.zero_offset_rad[j]);
  m.v_des = static_cast<float>(s * r * c.qd_des);
  m.kp = static_cast<float>(c.kp * gain_scale);
  m.kd = static_cast<float>(c.kd * gain_scale);
  m.t_ff = static_cast<float>(s * c.tau_ff / r);
  return m;
}

void LegCanDriver::from_frame(int j, const mc_reply& rep, double* q, double* qd, double* tau) const {
  const double r = cfg_.output_ratio[j], s = cfg_.sign[j];
  *q = s * (rep.p - cfg_.zero_offset_rad[j]) / r;
  *qd = s * rep.v / r;
  *tau = s * rep.t * r;
}

bool LegCanDriver::send_frame(const mc_frame& f) {
  struct can_frame cf;
  can_frame_from_mc(&f, &cf);
  if (can_transport_send(bus_, &cf) != 0) {
    error_ = can_transport_last_error(bus_);
    return false;
  }
  return true;
}

bool LegCanDriver::send_command(const LegCommand& cmd, double now_s) {
  for (const JointCommand& c : cmd)
    if (!std::isfinite(c.q_des) || !std::isfinite(c.qd_des) || !std::isfinite(c.kp) || !std::isfinite(c.kd) ||
        !std::isfinite(c.tau_ff)) {
      error_ = "refused a non-finite joint command";
      return false;
    }
  mc_frame frames[kMotorsPerLeg];
  for (int j = 0; j < kMotorsPerLeg; ++j) {
    const mc_command m = to_frame(j, cmd[j]);
    mc_pack_command(static_cast<uint32_t>(MC_ID_ABAD + j), &m, &cfg_.ranges[j], &frames[j]);
  }
  return send_all(frames, now_s);
}

bool LegCanDriver::send_all(const mc_frame (&frames)[kMotorsPerLeg], double now_s) {
  bool ok = true;
  for (int j = 0; j < kMotorsPerLeg; ++j) {
    if (!send_frame(frames[j])) {
      ok = false;
      continue;
    }
    fb_.motor[j].awaiting = true;
    sent_at_s_[j] = now_s;
  }
  return ok;
}

void LegCanDriver::handle(const struct can_frame& cf, double now_s) {
  mc_frame f;
  mc_reply rep;
  can_frame_to_mc(&cf, &f);
  const int j = f.dlc >= 1 ? f.data[0] - MC_ID_ABAD : -1;  // the reply names its motor, whose ranges decode it
  if (j < 0 || j >= kMotorsPerLeg || mc_unpack_reply(&f, &cfg_.ranges[j], &rep) != 0) {
    fb_.unexpected_frames++;
    return;
  }
  MotorFeedback& m = fb_.motor[j];
  from_frame(j, rep, &m.q, &m.qd, &m.tau);
  m.last_reply_s = now_s;
  m.awaiting = false;
  m.timed_out = false;
  m.replies++;
}

bool LegCanDriver::awaiting_any() const {
  for (const MotorFeedback& m : fb_.motor)
    if (m.awaiting) return true;
  return false;
}

int LegCanDriver::receive(double now_s, int timeout_ms) {
  int n = 0;
  struct can_frame cf;
  // Wait for the awaited replies; afterwards take whatever else is already queued.
  while (true) {
    const int wait = awaiting_any() ? timeout_ms : 0;
    const int rc = can_transport_recv(bus_, &cf, wait);
    if (rc < 0) {
      error_ = can_transport_last_error(bus_);
      break;
    }
    if (rc == 0) break;
    handle(cf, now_s);
    ++n;
  }
  update_status(now_s);
  return n;
}

void LegCanDriver::update_status(double now_s) {
  bool valid = true;
  for (int j = 0; j < kMotorsPerLeg; ++j) {
    MotorFeedback& m = fb_.motor[j];
    if (m.awaiting && now_s - sent_at_s_[j] >= cfg_.reply_timeout_s - 1e-12) {
      m.awaiting = false;
      m.timed_out = true;
      m.timeouts++;
    }
    m.stale = m.last_reply_s < 0.0 || now_s - m.last_reply_s > cfg_.stale_after_s + 1e-12;
    if (m.stale || m.timed_out) valid = false;
  }
  fb_.valid = valid;
}

bool LegCanDriver::special_all(uint8_t code, double now_s, int timeout_ms) {
  mc_frame frames[kMotorsPerLeg];
  for (int j = 0; j < kMotorsPerLeg; ++j) mc_pack_special(static_cast<uint32_t>(MC_ID_ABAD + j), code, &frames[j]);
  if (!send_all(frames, now_s)) return false;
  receive(now_s, timeout_ms);
  for (const MotorFeedback& m : fb_.motor)
    if (m.awaiting || m.timed_out) return false;
  return true;
}

bool LegCanDriver::enter_motor_mode(double now_s, int timeout_ms) {
  // Overwrite whatever command the motors latched at rest.  Its replies are awaited only when there is a
  // timeout to wait: with 0 (the in-process path) both sets of replies come at the boards' next tick.
  if (!send_command(LegCommand{}, now_s)) return false;
  if (timeout_ms > 0) receive(now_s, timeout_ms);
  return special_all(MC_SPECIAL_ENTER_MOTOR, now_s, timeout_ms);
}
bool LegCanDriver::exit_motor_mode(double now_s, int timeout_ms) {
  return special_all(MC_SPECIAL_EXIT_MOTOR, now_s, timeout_ms);
}
bool LegCanDriver::set_zero(double now_s, int timeout_ms) { return special_all(MC_SPECIAL_SET_ZERO, now_s, timeout_ms); }

}  // namespace cheetah::hw
