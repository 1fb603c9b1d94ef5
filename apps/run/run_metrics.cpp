#include "apps/run/run_metrics.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace cheetah::run {
namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double pos = q * (v.size() - 1);
  const std::size_t i = static_cast<std::size_t>(pos);
  const double frac = pos - i;
  return i + 1 < v.size() ? v[i] * (1 - frac) + v[i + 1] * frac : v.back();
}

Eigen::Vector2d body_xy_velocity(const TickSample& s) {
  const double c = std::cos(s.rpy[2]), sn = std::sin(s.rpy[2]);
  return {c * s.v_W[0] + sn * s.v_W[1], -sn * s.v_W[0] + c * s.v_W[1]};
}

}  // namespace

RunMetrics::RunMetrics(const MetricsConfig& cfg) : cfg_(cfg) {
  ticks_.reserve(1 << 16);
}

void RunMetrics::add(const TickSample& s) {
  ticks_.push_back(s);
  if (!fell_) {
    const double tilt = std::max(std::abs(s.rpy[0]), std::abs(s.rpy[1])) * kRadToDeg;
    if (!s.p_W.allFinite() || !s.rpy.allFinite()) {
      fall_cause_ = "non-finite state";
    } else if (!s.ground_contact.empty()) {
      fall_cause_ = s.ground_contact + " touched the ground";
    } else if (tilt > cfg_.fall_tilt_deg) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "tilt %.1f deg", tilt);
      fall_cause_ = buf;
    }
    if (!fall_cause_.empty()) {
      fell_ = true;
      t_fall_ = s.t;
    }
  }
  while (!pending_.empty() && pending_.begin()->first <= s.t + 1e-9) {
    const Eigen::Matrix<double, 12, 1> x = pending_.begin()->second;
    pending_.erase(pending_.begin());
    if (fell_ || !s.tracking || !x.allFinite()) continue;
    pred_sq_[0] += (x.segment<3>(6) - s.v_W).squaredNorm();
    pred_sq_[1] += (x.segment<2>(3) - s.rpy.head<2>()).squaredNorm();
    pred_sq_[2] += std::pow(x[11] - s.yaw_rate, 2);
    pred_sq_[3] += std::pow(x[2] - s.p_W.z(), 2);
    ++pred_n_;
  }
}

void RunMetrics::add_prediction(double t_due, const Eigen::Matrix<double, 12, 1>& x_pred) {
  if (!fell_) pending_.emplace(t_due, x_pred);
}

void RunMetrics::mark_disturbance(double t) { disturbances_.push_back(t); }

void RunMetrics::add_pitch_error(double e) {
  if (fell_ || !std::isfinite(e)) return;
  pitch_sum_ += e;
  pitch_sq_ += e * e;
  ++pitch_n_;
}

void RunMetrics::add_step_error(double nominal_m, double target_m) {
  if (fell_ || !std::isfinite(nominal_m) || !std::isfinite(target_m)) return;
  step_sum_ += nominal_m;
  step_target_sum_ += target_m;
  ++step_n_;
}

void RunMetrics::add_solve(double t_request, double solve_ms) {
  solve_t_.push_back(t_request);
  solve_ms_.push_back(solve_ms);
}

RunMetrics::Summary RunMetrics::summary() const {
  Summary s;
  s.fell = fell_;
  s.time_to_fall_s = t_fall_;
  s.fall_cause = fall_cause_;
  s.real_time_factor = rtf_;
  s.pitch_error_samples = pitch_n_;
  if (pitch_n_ > 0) {
    s.pitch_error_mean_rad = pitch_sum_ / pitch_n_;
    s.pitch_error_std_rad = std::sqrt(std::max(0.0, pitch_sq_ / pitch_n_ - s.pitch_error_mean_rad * s.pitch_error_mean_rad));
  }
  s.touchdowns = step_n_;
  if (step_n_ > 0) {
    s.step_error_mean_m = step_sum_ / step_n_;
    s.step_target_error_mean_m = step_target_sum_ / step_n_;
  }
  s.prediction_samples = pred_n_;
  if (pred_n_ > 0) {
    s.prediction_vel_rmse = std::sqrt(pred_sq_[0] / pred_n_);
    s.prediction_tilt_rmse_rad = std::sqrt(pred_sq_[1] / pred_n_);
    s.prediction_yaw_rate_rmse = std::sqrt(pred_sq_[2] / pred_n_);
    s.prediction_height_rmse_m = std::sqrt(pred_sq_[3] / pred_n_);
  }
  if (ticks_.empty()) return s;
  const double t0 = ticks_.front().t;
  s.duration_s = ticks_.back().t - t0;
  double sx = 0, sy = 0, sw = 0, sr = 0, sp = 0, sev = 0;
  long n_track = 0, n_all = 0, n_fallback = 0, n_est = 0;
  double max_est_pos = 0;
  for (const auto& k : ticks_) {
    if (fell_ && k.t >= t_fall_) break;
    ++n_all;
    if (k.fallback) ++n_fallback;
    const double roll = std::abs(k.rpy[0]) * kRadToDeg, pitch = std::abs(k.rpy[1]) * kRadToDeg;
    if (k.t - t0 >= cfg_.skip_initial_s) {
      s.max_abs_roll_deg = std::max(s.max_abs_roll_deg, roll);
      s.max_abs_pitch_deg = std::max(s.max_abs_pitch_deg, pitch);
      sr += roll;
      sp += pitch;
      if (k.tracking) {
        const Eigen::Vector2d v = body_xy_velocity(k);
        sx += std::pow(v[0] - k.v_cmd_B[0], 2);
        sy += std::pow(v[1] - k.v_cmd_B[1], 2);
        sw += std::pow(k.yaw_rate - k.yaw_rate_cmd, 2);
        ++n_track;
      }
    }
    if (k.est_valid) {
      ++n_est;
      sev += (k.v_est_W - k.v_W).squaredNorm();
      max_est_pos = std::max(max_est_pos, (k.p_est_W - k.p_W).head<2>().norm());
    }
  }
  const long n_angle = std::max<long>(1, std::count_if(ticks_.begin(), ticks_.end(), [&](const TickSample& k) {
                                        return k.t - t0 >= cfg_.skip_initial_s && !(fell_ && k.t >= t_fall_);
                                      }));
  s.mean_abs_roll_deg = sr / n_angle;
  s.mean_abs_pitch_deg = sp / n_angle;
  if (n_track > 0) {
    s.vx_rmse = std::sqrt(sx / n_track);
    s.vy_rmse = std::sqrt(sy / n_track);
    s.yaw_rate_rmse = std::sqrt(sw / n_track);
  }
  s.fallback_fraction = n_all ? double(n_fallback) / n_all : 0.0;
  if (n_est) {
    s.est_vel_rmse = std::sqrt(sev / n_est);
    s.est_pos_err_m = max_est_pos;
  }
  s.distance_m = (ticks_.back().p_W - ticks_.front().p_W).head<2>().norm();
  for (std::size_t i = 1; i < ticks_.size(); ++i) {
    const TickSample& k = ticks_[i];
    if (fell_ && k.t >= t_fall_) break;
    if (!k.self_contact) continue;
    s.self_contact_s += k.t - ticks_[i - 1].t;
    if (s.first_self_contact_s < 0) s.first_self_contact_s = k.t - t0;
  }

  // Recovery: after the last disturbance, the first time from which velocity error and tilt stay small for
  // the settle window.
  s.recovered = !fell_;
  if (!disturbances_.empty()) {
    const double td = *std::max_element(disturbances_.begin(), disturbances_.end());
    s.recovered = false;
    double settled_since = -1.0;
    for (const auto& k : ticks_) {
      if (k.t < td) continue;
      if (fell_ && k.t >= t_fall_) break;
      const Eigen::Vector2d err = body_xy_velocity(k) - k.v_cmd_B;
      const double tilt = std::max(std::abs(k.rpy[0]), std::abs(k.rpy[1])) * kRadToDeg;
      const bool ok = err.norm() < cfg_.recover_vel_err && tilt < cfg_.recover_tilt_deg;
      if (!ok) {
        settled_since = -1.0;
      } else {
        if (settled_since < 0) settled_since = k.t;
        if (k.t - settled_since >= cfg_.settle_window_s) {
          s.recovered = true;
          s.recovery_time_s = settled_since - td;
          break;
        }
      }
    }
    if (!s.recovered) s.recovery_time_s = -1.0;
  }

  s.rpc_solves = static_cast<long>(solve_ms_.size());
  s.solve_ms_median = percentile(solve_ms_, 0.5);
  s.solve_ms_p99 = percentile(solve_ms_, 0.99);
  if (solve_t_.size() > 1) {
    std::vector<double> rates;
    for (std::size_t i = 1; i < solve_t_.size(); ++i) {
      const double dt = solve_t_[i] - solve_t_[i - 1];
      if (dt > 0) rates.push_back(1.0 / dt);
    }
    s.rpc_rate_hz_median = percentile(rates, 0.5);
  }
  return s;
}

std::string RunMetrics::to_json(const Summary& s) {
  std::ostringstream o;
  o.precision(6);
  auto num = [&](const char* k, double v, bool last = false) {
    o << "\"" << k << "\": " << (std::isfinite(v) ? v : -1.0) << (last ? "" : ", ");
  };
  o << "{";
  o << "\"fell\": " << (s.fell ? "true" : "false") << ", ";
  num("time_to_fall_s", s.time_to_fall_s);
  o << "\"fall_cause\": \"" << s.fall_cause << "\", ";
  num("vx_rmse", s.vx_rmse);
  num("vy_rmse", s.vy_rmse);
  num("yaw_rate_rmse", s.yaw_rate_rmse);
  num("max_abs_roll_deg", s.max_abs_roll_deg);
  num("max_abs_pitch_deg", s.max_abs_pitch_deg);
  num("mean_abs_roll_deg", s.mean_abs_roll_deg);
  num("mean_abs_pitch_deg", s.mean_abs_pitch_deg);
  o << "\"recovered\": " << (s.recovered ? "true" : "false") << ", ";
  num("recovery_time_s", s.recovery_time_s);
  o << "\"rpc_solves\": " << s.rpc_solves << ", ";
  o << "\"rpc_failures\": " << s.rpc_failures << ", ";
  o << "\"rpc_status_failures\": {";
  for (auto it = s.rpc_status_failures.begin(); it != s.rpc_status_failures.end(); ++it)
    o << (it == s.rpc_status_failures.begin() ? "" : ", ") << "\"" << it->first << "\": " << it->second;
  o << "}, ";
  num("rpc_rate_hz_median", s.rpc_rate_hz_median);
  num("solve_ms_median", s.solve_ms_median);
  num("solve_ms_p99", s.solve_ms_p99);
  num("fallback_fraction", s.fallback_fraction);
  num("est_pos_err_m", s.est_pos_err_m);
  num("est_vel_rmse", s.est_vel_rmse);
  num("real_time_factor", s.real_time_factor);
  num("distance_m", s.distance_m);
  num("self_contact_s", s.self_contact_s);
  num("first_self_contact_s", s.first_self_contact_s);
  num("duration_s", s.duration_s);
  o << "\"heuristics\": [";
  for (std::size_t i = 0; i < s.heuristics.size(); ++i) o << (i ? ", " : "") << "\"" << s.heuristics[i] << "\"";
  o << "], \"adaptation\": [";
  for (std::size_t i = 0; i < s.adaptation.size(); ++i) o << (i ? ", " : "") << "\"" << s.adaptation[i] << "\"";
  o << "], \"adapted\": {";
  num("pitch_a1", s.pitch_a1);
  num("pitch_a0", s.pitch_a0);
  o << "\"step_a1\": [" << s.step_a1[0] << ", " << s.step_a1[1] << "], \"step_a0\": [" << s.step_a0[0] << ", "
    << s.step_a0[1] << "], \"cycles\": " << s.adaptation_cycles << "}, ";
  num("pitch_error_mean_rad", s.pitch_error_mean_rad);
  num("pitch_error_std_rad", s.pitch_error_std_rad);
  o << "\"pitch_error_samples\": " << s.pitch_error_samples << ", ";
  num("step_error_mean_m", s.step_error_mean_m);
  num("step_target_error_mean_m", s.step_target_error_mean_m);
  o << "\"touchdowns\": " << s.touchdowns << ", ";
  num("prediction_vel_rmse", s.prediction_vel_rmse);
  num("prediction_tilt_rmse_rad", s.prediction_tilt_rmse_rad);
  num("prediction_yaw_rate_rmse", s.prediction_yaw_rate_rmse);
  num("prediction_height_rmse_m", s.prediction_height_rmse_m);
  o << "\"prediction_samples\": " << s.prediction_samples << "}";
  return o.str();
}

}  // namespace cheetah::run
