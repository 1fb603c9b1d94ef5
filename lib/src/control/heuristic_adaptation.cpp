#include "control/heuristic_adaptation.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "heuristics/heuristics.h"

namespace cheetah::control {
namespace {

double clamp(double v, double lo, double hi) { return std::min(hi, std::max(lo, v)); }

}  // namespace

std::string AdaptationConfig::names() const {
  std::string s;
  if (pitch) s = "pitch";
  if (stepping) s += s.empty() ? "stepping" : ",stepping";
  return s;
}

void parse_adaptation_list(const std::string& spec, AdaptationConfig* cfg) {
  const std::string valid = "valid: none, pitch, stepping";
  bool pitch = false, stepping = false;
  if (spec != "none") {
    std::istringstream is(spec);
    std::string item;
    int n = 0;
    while (std::getline(is, item, ',')) {
      ++n;
      bool* flag = item == "pitch" ? &pitch : item == "stepping" ? &stepping : nullptr;
      if (item.empty()) throw std::invalid_argument("an empty item in '" + spec + "' (" + valid + ")");
      if (!flag) throw std::invalid_argument("unknown adaptation '" + item + "' (" + valid + ")");
      if (*flag) throw std::invalid_argument("adaptation '" + item + "' listed twice");
      *flag = true;
    }
    if (n == 0 || spec.back() == ',') throw std::invalid_argument("an empty item in '" + spec + "' (" + valid + ")");
  }
  cfg->pitch = pitch;
  cfg->stepping = stepping;
}

LinearHeuristicLaw::LinearHeuristicLaw(const LinearLawParams& params, double a1, double a0)
    : p_(params), a1_file_(a1), a0_file_(a0), a1_(a1), a0_(a0) {}

void LinearHeuristicLaw::add(double error, double v) {
  if (!std::isfinite(error) || !std::isfinite(v)) return;
  sum_e_ += error;
  sum_v_ += v;
  ++n_;
}

void LinearHeuristicLaw::drop_cycle() {
  sum_e_ = sum_v_ = 0.0;
  n_ = 0;
}

LinearHeuristicLaw::Update LinearHeuristicLaw::end_cycle() {
  if (n_ == 0) return Update::kNone;
  const double S = sum_e_ / n_, v = sum_v_ / n_;
  drop_cycle();
  last_error_ = S;
  last_v_ = v;
  if (std::abs(v) < p_.v_min) {
    a0_ = clamp(a0_ + clamp(p_.k0 * S, -p_.max_step_a0, p_.max_step_a0), a0_file_ - p_.range_a0,
                a0_file_ + p_.range_a0);
    return Update::kA0;
  }
  a1_ = clamp(a1_ + clamp(p_.k1 * S / v, -p_.max_step_a1, p_.max_step_a1), a1_file_ - p_.range_a1,
              a1_file_ + p_.range_a1);
  return Update::kA1;
}

HeuristicAdaptation::HeuristicAdaptation(const AdaptationConfig& cfg, const HeuristicParams& hp)
    : cfg_(cfg),
      pitch_(cfg.pitch_law, hp.orient_a1[1], hp.orient_a0[1]),
      step_a1_file_(hp.step_trans_a1.head<2>()),
      step_a0_file_(hp.step_trans_a0.head<2>()) {
  for (int j = 0; j < 2; ++j) step_[j] = LinearHeuristicLaw(cfg.stepping_law, step_a1_file_[j], step_a0_file_[j]);
  publish();
}

void HeuristicAdaptation::drop_cycle() {
  pitch_.drop_cycle();
  for (auto& s : step_) s.drop_cycle();
}

void HeuristicAdaptation::end_cycle() {
  if (cfg_.pitch) pitch_.end_cycle();
  if (cfg_.stepping)
    for (auto& s : step_) s.end_cycle();
  drop_cycle();  // the laws that are off keep no samples
  ++values_.cycles;
}

void HeuristicAdaptation::publish() {
  values_.pitch = cfg_.pitch;
  values_.stepping = cfg_.stepping;
  values_.pitch_a1 = pitch_.a1();
  values_.pitch_a0 = pitch_.a0();
  for (int j = 0; j < 2; ++j) {
    values_.step_a1[j] = step_[j].a1();
    values_.step_a0[j] = step_[j].a0();
  }
}

void HeuristicAdaptation::update(const AdaptationInput& in) {
  const int n = std::min(in.num_legs, kMaxLegs);
  for (int i = 0; i < kMaxLegs; ++i) td_[i].touchdown = false;
  if (!in.cycling || in.gait_id != gait_id_ || !was_cycling_) {
    // Not stepping, or the phase may jump (a new gait, locomotion starting): wait for the next wrap.
    drop_cycle();
    armed_ = false;
  } else if (in.overall_phase < prev_phase_ - 0.5) {  // Phi_0 wrapped 1 -> 0: a cycle ended
    if (armed_) end_cycle();
    drop_cycle();
    armed_ = true;
  }
  was_cycling_ = in.cycling;
  gait_id_ = in.gait_id;
  prev_phase_ = in.overall_phase;

  const Eigen::Matrix3d Rz = heuristics::rotation_yaw(in.yaw_est);
  // The shift the learned stepping parameters add to every footstep (heading frame), as
  // rpc::heuristic_footstep_W applies them: step_scale (a1 .* v + a0) against the file's values.
  Eigen::Vector2d shift_H = Eigen::Vector2d::Zero();
  if (cfg_.stepping)
    shift_H = in.step_scale * ((values_.step_a1 - step_a1_file_).cwiseProduct(in.v_cmd_H) +
                               (values_.step_a0 - step_a0_file_));
  for (int i = 0; i < n && in.scheduled; ++i) {
    const bool stance = in.scheduled[i] != 0;
    if (in.cycling && stance && !prev_scheduled_[i] && has_target_[i] && in.p_foot_W) {
      TouchdownTelemetry& td = td_[i];
      td.touchdown = true;
      td.target_W = swing_target_W_[i];
      td.nominal_W = swing_target_W_[i] - Rz * Eigen::Vector3d(shift_H.x(), shift_H.y(), 0.0);
      // Desired (the nominal footstep) minus actual (where the foot is), heading frame.
      const Eigen::Vector3d e_H = Rz.transpose() * (td.nominal_W - in.p_foot_W[i]);
      for (int j = 0; j < 2; ++j) step_[j].add(e_H[j], in.v_cmd_H[j]);
    }
    if (!stance && in.footstep_W) {
      swing_target_W_[i] = in.footstep_W[i];
      has_target_[i] = true;
    }
    if (!in.cycling) has_target_[i] = false;
    prev_scheduled_[i] = stance ? 1 : 0;
  }
  if (in.cycling) pitch_.add(0.0 - in.pitch_est, in.v_cmd_H.x());
  publish();
}

}  // namespace cheetah::control
