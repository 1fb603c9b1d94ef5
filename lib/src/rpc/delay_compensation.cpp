#include "rpc/delay_compensation.h"

#include <algorithm>
#include <cmath>

#include "rpc/rpc_plan.h"
#include "rpc/segmentation.h"

namespace cheetah::rpc {

SolveTimeFilter::SolveTimeFilter(double alpha, double initial_s) : alpha_(alpha), value_(initial_s) {}

void SolveTimeFilter::update(double measured_s) {
  if (!std::isfinite(measured_s) || measured_s < 0.0) return;
  value_ += alpha_ * (measured_s - value_);
  ++count_;
}

StateVec predict_state(const StateVec& x, const AppliedInputs& u, const RpcPhysics& physics, double dt) {
  if (!(dt > 0.0)) return x;
  const Eigen::Vector3d p = x.segment<3>(0);
  Eigen::Vector3d force = Eigen::Vector3d::Zero(), torque = Eigen::Vector3d::Zero();
  for (int i = 0; i < u.num_legs; ++i) {
    if (!u.stance || !u.stance[i]) continue;
    force += u.f_W[i];
    torque += (u.p_foot_W[i] - p).cross(u.f_W[i]);
  }
  const Eigen::Vector3d a = force / physics.mass - Eigen::Vector3d(0.0, 0.0, physics.gravity);
  const double c = std::cos(x[5]), s = std::sin(x[5]);
  Eigen::Matrix3d Rz;
  Rz << c, -s, 0, s, c, 0, 0, 0, 1;
  const Eigen::Vector3d alpha = physics.inertia_B.inverse() * (Rz.transpose() * torque);
  StateVec out = x;
  out.segment<3>(0) += x.segment<3>(6) * dt + 0.5 * a * dt * dt;
  out.segment<3>(3) += x.segment<3>(9) * dt + 0.5 * alpha * dt * dt;
  out.segment<3>(6) += a * dt;
  out.segment<3>(9) += alpha * dt;
  return out;
}

namespace {
// The previous plan's segment at controller time t, -1 when it has none there (or no plan).
int segment_of(const PreviousSolve* prev, double t) {
  if (!prev || !prev->valid || prev->dt.empty() || prev->solution.x.size() != prev->dt.size() + 1 ||
      prev->solution.f_W.size() != prev->dt.size() || prev->solution.r_W.size() != prev->dt.size())
    return -1;
  double t0 = prev->t_start;
  for (int j = 0; j < static_cast<int>(prev->dt.size()); ++j) {
    if (t >= t0 && t < t0 + prev->dt[j]) return j;
    t0 += prev->dt[j];
  }
  return -1;
}
}  // namespace

bool planned_state_at(const PreviousSolve& prev, double t, StateVec* x) {
  const int k = segment_of(&prev, t);
  if (k < 0) return false;
  double t0 = prev.t_start;
  for (int j = 0; j < k; ++j) t0 += prev.dt[j];
  const double a = prev.dt[k] > 0.0 ? (t - t0) / prev.dt[k] : 0.0;
  *x = (1.0 - a) * prev.solution.x[k] + a * prev.solution.x[k + 1];
  return true;
}

StateVec predict_state_scheduled(const StateVec& x, const AppliedInputs& now, const PreviousSolve* prev,
                                 double t_now, const GaitDef& gait, const double* leg_phase,
                                 const RpcPhysics& physics, double dt, const TrackingGains& fb) {
  if (!(dt > 0.0)) return x;
  const int F = std::min(now.num_legs, static_cast<int>(kPlanMaxLegs));
  const int n_steps = std::max(1, static_cast<int>(std::ceil(dt / kPredictionStep_s - 1e-9)));
  const double h = dt / n_steps;
  Eigen::Vector3d f[kPlanMaxLegs], foot[kPlanMaxLegs];
  uint8_t stance[kPlanMaxLegs];
  StateVec y = x;
  for (int s = 0; s < n_steps; ++s) {
    const double tau = (s + 0.5) * h;  // the step's midpoint: which segment and which contact mode
    const int k = segment_of(prev, t_now + tau);
    int n_stance = 0;
    for (int i = 0; i < F; ++i) {
      double ph = leg_phase[i] + (gait.is_static() ? 0.0 : tau / gait.period_s);
      ph -= std::floor(ph);
      stance[i] = scheduled_stance(gait, ph) ? 1 : 0;
      n_stance += stance[i];
    }
    for (int i = 0; i < F; ++i) {
      const bool was_stance = now.stance && now.stance[i];
      foot[i] = now.p_foot_W[i];
      f[i].setZero();
      if (!stance[i]) continue;
      if (k >= 0 && prev->contact[k][i]) {
        f[i] = prev->solution.f_W[k][i];
        if (!was_stance) foot[i] = prev->solution.x[k].head<3>() + prev->solution.r_W[k][i];
      } else if (was_stance) {
        f[i] = now.f_W[i];
      } else {
        f[i] = Eigen::Vector3d(0.0, 0.0, physics.mass * physics.gravity / std::max(1, n_stance));
      }
    }
    AppliedInputs u;
    u.num_legs = F;
    u.f_W = f;
    u.p_foot_W = foot;
    u.stance = stance;
    StateVec xp;
    if (fb.enabled() && k >= 0 && planned_state_at(*prev, t_now + tau, &xp))
      add_tracking_feedback(xp, y, physics, fb, F, stance, foot, f);
    y = predict_state(y, u, physics, h);
  }
  return y;
}

void predict_phases(const GaitDef& gait, double dt, double* leg_phase, int num_legs) {
  if (gait.is_static() || !(dt > 0.0)) return;
  const double dphi = dt / gait.period_s;
  for (int i = 0; i < num_legs; ++i) {
    const double v = leg_phase[i] + dphi;
    leg_phase[i] = v - std::floor(v);
  }
}

}  // namespace cheetah::rpc
