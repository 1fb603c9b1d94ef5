#include "gait/gait_scheduler.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace cheetah {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double wrap01(double x) {
  x -= std::floor(x);
  return x >= 1.0 ? 0.0 : x;
}
// Signed shortest distance on the unit circle, in [-0.5, 0.5).
double wrap_half(double x) { return wrap01(x + 0.5) - 0.5; }

}  // namespace

GaitScheduler::GaitScheduler(int num_legs, const GaitSchedulerParams& params)
    : num_legs_(num_legs), params_(params) {
  if (num_legs < 1 || num_legs > kGaitMaxLegs)
    throw std::invalid_argument("GaitScheduler: num_legs must be in 1.." + std::to_string(kGaitMaxLegs));
  if (!(params.period_min_s > 0.0) || !(params.period_max_s >= params.period_min_s) ||
      !std::isfinite(params.period_max_s))
    throw std::invalid_argument("GaitScheduler: need 0 < period_min_s <= period_max_s < inf");
  if (!(params.max_phase_correction >= 0.0 && params.max_phase_correction < 1.0))
    throw std::invalid_argument("GaitScheduler: max_phase_correction must be in [0, 1)");
  if (!(params.phase_correction_gain >= 0.0) || !std::isfinite(params.phase_correction_gain))
    throw std::invalid_argument("GaitScheduler: phase_correction_gain must be finite and >= 0");
  gait_.id = GaitId::kStand;
  gait_.period_s = kInf;
  gait_.switching_phase = 1.0;
  gait_.num_legs = num_legs;
  for (int i = 0; i < num_legs; ++i) gait_.offset[i] = 0.5;
  previous_ = gait_;
  period_s_ = kInf;
  moving_period_s_ = 0.5;
  for (int i = 0; i < num_legs_; ++i) {
    phase_[i] = 0.5;
    sw_[i] = 1.0;
  }
}

bool GaitScheduler::set_gait(const std::string& name) {
  const GaitDef* g = find_gait(name);
  if (!g || g->num_legs != num_legs_) return false;
  set_gait(*g);
  return true;
}

void GaitScheduler::set_gait(const GaitDef& g) {
  if (g.num_legs != num_legs_)
    throw std::invalid_argument(std::string("GaitScheduler::set_gait: gait '") + g.name() + "' has " +
                                std::to_string(g.num_legs) + " offsets, expected " +
                                std::to_string(num_legs_));
  if (!(g.switching_phase > 0.0 && g.switching_phase <= 1.0))
    throw std::invalid_argument(std::string("GaitScheduler::set_gait: switching_phase of '") + g.name() + "' not in (0, 1]");
  if (!g.is_static() && !(g.period_s > 0.0))
    throw std::invalid_argument(std::string("GaitScheduler::set_gait: period of '") + g.name() + "' must be > 0");
  for (int i = 0; i < g.num_legs; ++i)
    if (!std::isfinite(g.offset[i])) throw std::invalid_argument("GaitScheduler::set_gait: non-finite offset");

  bool all_standing = gait_.is_static();
  for (int i = 0; i < num_legs_ && all_standing; ++i) all_standing = phase_[i] <= sw_[i];

  if (!gait_.is_static()) previous_ = gait_;
  gait_ = g;
  if (g.is_static()) {
    period_s_ = kInf;
    // Legs in stance hold it from now on; swinging legs keep their switching phase until touchdown.
    for (int i = 0; i < num_legs_; ++i)
      if (phase_[i] <= sw_[i]) sw_[i] = 1.0;
    return;
  }
  period_s_ = std::clamp(g.period_s, params_.period_min_s, params_.period_max_s);
  moving_period_s_ = period_s_;
  if (all_standing) {
    // Stand has no phase to keep: start the new gait at its offsets.
    phase0_ = 0.0;
    for (int i = 0; i < num_legs_; ++i) {
      phase_[i] = wrap01(g.offset[i]);
      sw_[i] = g.switching_phase;
    }
  }
  // Otherwise phases continue; each leg adopts the new switching phase at its next touchdown and glides to the
  // new offset through the bounded phase correction.
}

void GaitScheduler::set_period(double period_s, bool clamp) {
  if (!(period_s > 0.0) || !std::isfinite(period_s))
    throw std::invalid_argument("GaitScheduler::set_period: period must be finite and > 0");
  if (gait_.is_static()) return;
  period_s_ = clamp ? std::clamp(period_s, params_.period_min_s, params_.period_max_s) : period_s;
  moving_period_s_ = period_s_;
}

double GaitScheduler::adapted_period(double height_m, const double v_xy_W[2], double yaw_rate,
                                     const double* r_xy_legs, double swing_time_s) const {
  double speed = 0.0;
  for (int i = 0; i < num_legs_; ++i) {
    const double rx = r_xy_legs ? r_xy_legs[2 * i] : 0.0, ry = r_xy_legs ? r_xy_legs[2 * i + 1] : 0.0;
    const double vx = v_xy_W[0] - yaw_rate * ry, vy = v_xy_W[1] + yaw_rate * rx;
    speed = std::max(speed, std::hypot(vx, vy));
  }
  if (!std::isfinite(speed) || !std::isfinite(height_m) || !std::isfinite(swing_time_s))
    return params_.period_max_s;
  const double stance_travel = 2.0 * height_m * std::tan(params_.alpha_max_rad);
  if (speed < 1e-9) return params_.period_max_s;
  return std::clamp(stance_travel / speed + swing_time_s, params_.period_min_s, params_.period_max_s);
}

double GaitScheduler::phase_rate(int i) const {
  if (gait_.is_static()) {
    if (phase_[i] <= sw_[i]) return 0.0;         // frozen in stance
    return 1.0 / moving_period_s_;              // finishing its step
  }
  return (1.0 + correction_[i]) / period_s_;
}

void GaitScheduler::update(double dt) {
  if (!(dt >= 0.0) || !std::isfinite(dt)) throw std::invalid_argument("GaitScheduler::update: bad dt");
  if (!gait_.is_static()) {
    // The correction comes from the state at the start of the step, so a leg on its offset stays exactly on it.
    for (int i = 0; i < num_legs_; ++i) {
      const double err = wrap_half(phase0_ + gait_.offset[i] - phase_[i]);
      correction_[i] = std::clamp(params_.phase_correction_gain * err, -params_.max_phase_correction,
                                  params_.max_phase_correction);
    }
    phase0_ = wrap01(phase0_ + dt / period_s_);
  } else {
    for (int i = 0; i < num_legs_; ++i) correction_[i] = 0.0;
  }
  for (int i = 0; i < num_legs_; ++i) {
    const double rate = phase_rate(i);
    if (rate == 0.0) continue;
    double p = phase_[i] + rate * dt;
    if (p >= 1.0) {  // touchdown: the new cycle uses the gait's switching phase
      p -= std::floor(p);
      sw_[i] = gait_.is_static() ? 1.0 : gait_.switching_phase;
      if (gait_.is_static()) p = 0.0;  // freeze at the start of stance
    }
    phase_[i] = p;
  }
}

LegSchedule GaitScheduler::leg(int i) const {
  if (i < 0 || i >= num_legs_) throw std::out_of_range("GaitScheduler::leg: index out of range");
  LegSchedule s;
  s.phase = phase_[i];
  s.switching_phase = sw_[i];
  s.stance = phase_[i] <= sw_[i];
  const double rate = phase_rate(i);
  if (s.stance) {
    s.subphase = sw_[i] > 0.0 ? std::min(1.0, phase_[i] / sw_[i]) : 1.0;
    s.time_remaining_s = rate > 0.0 ? (sw_[i] - phase_[i]) / rate : kInf;
  } else {
    s.subphase = std::clamp((phase_[i] - sw_[i]) / (1.0 - sw_[i]), 0.0, 1.0);
    s.time_remaining_s = (1.0 - phase_[i]) / rate;
  }
  const double T = gait_.is_static() ? (s.stance ? kInf : moving_period_s_) : period_s_;
  s.stance_duration_s = (gait_.is_static() ? kInf : sw_[i] * T);
  s.swing_duration_s = (1.0 - sw_[i]) * (std::isfinite(T) ? T : moving_period_s_);
  return s;
}

double GaitScheduler::phase_at(double t_ahead_s, int i) const {
  if (i < 0 || i >= num_legs_) throw std::out_of_range("GaitScheduler::phase_at: index out of range");
  if (!(t_ahead_s >= 0.0)) t_ahead_s = 0.0;
  if (gait_.is_static()) {
    if (phase_[i] <= sw_[i]) return phase_[i];
    return phase_[i] + t_ahead_s / moving_period_s_;  // unwrapped; the leg freezes at its touchdown
  }
  const double nominal = t_ahead_s / period_s_;
  const double err = wrap_half(phase0_ + gait_.offset[i] - phase_[i]);
  const double max_gain = params_.max_phase_correction * nominal;
  const double corr = std::copysign(std::min(std::fabs(err), max_gain), err);
  return phase_[i] + nominal + corr;  // unwrapped (may exceed 1)
}

bool GaitScheduler::contact_at(double t_ahead_s, int i) const {
  const double p = phase_at(t_ahead_s, i);
  if (gait_.is_static()) return phase_[i] <= sw_[i] || p >= 1.0 || p <= sw_[i];
  if (p < 1.0) return p <= sw_[i];
  return wrap01(p) <= gait_.switching_phase;
}

}  // namespace cheetah
