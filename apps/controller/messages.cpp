// Message builders and the status accumulator of cheetah-ctrl (see messages.h).
#include "apps/controller/messages.h"

#include <algorithm>
#include <cmath>

namespace cheetah::ctrl_app {
namespace {

double finite_or(double v, double fallback) { return std::isfinite(v) ? v : fallback; }
double probability(double p) { return std::isfinite(p) ? std::min(1.0, std::max(0.0, p)) : 0.0; }

}  // namespace

void fill_state_estimate(const StateEstimate& e, int64_t utime, state_estimate_t* out) {
  out->utime = utime;
  for (int i = 0; i < 3; ++i) {
    out->p_W[i] = e.p_W[i];
    out->v_W[i] = e.v_W[i];
    out->rpy[i] = e.rpy[i];
    out->omega_B[i] = e.omega_B[i];
  }
  const Eigen::Quaterniond q = e.quat_WB.normalized();
  out->quat_WB[0] = q.w();
  out->quat_WB[1] = q.x();
  out->quat_WB[2] = q.y();
  out->quat_WB[3] = q.z();
  for (int l = 0; l < 4; ++l)
    for (int i = 0; i < 3; ++i) out->p_foot_W[3 * l + i] = e.foot_W[l][i];
}

void fill_contact_estimate(const StateEstimate& e, const GaitScheduler& gait, const control::ControllerTelemetry& tel,
                           int64_t utime, contact_estimate_t* out) {
  out->utime = utime;
  for (int l = 0; l < 4; ++l) {
    const ContactEstimate& c = e.contact[l];
    out->p_contact[l] = probability(c.probability);
    out->p_phase[l] = probability(c.prior);
    out->p_height[l] = probability(c.p_height);
    out->p_force[l] = probability(c.p_force);
    for (int i = 0; i < 3; ++i) out->f_foot_est_W[3 * l + i] = finite_or(e.f_grf_W[l][i], 0.0);
    out->phase[l] = probability(gait.leg(l).phase);
    out->scheduled[l] = tel.scheduled_stance[l] ? 1 : 0;
    out->event[l] = static_cast<int8_t>(e.events[l].event);
  }
}

void fill_rpc_plan(const rpc::RpcPlan& plan, int64_t utime, rpc_plan_t* out) {
  const int n = std::max(0, std::min(plan.num_segments, rpc::kPlanMaxSegments));
  out->utime = utime;
  out->n = n;
  out->dt.resize(n);
  out->x.resize(n);
  out->contact.resize(n);
  out->r_W.resize(n);
  out->f_W.resize(n);
  for (int k = 0; k < n; ++k) {
    out->dt[k] = plan.dt[k];
    out->x[k].resize(12);
    out->contact[k].resize(4);
    out->r_W[k].resize(12);
    out->f_W[k].resize(12);
    for (int i = 0; i < 12; ++i) out->x[k][i] = plan.x[k][i];
    for (int l = 0; l < 4; ++l) {
      out->contact[k][l] = l < plan.num_legs ? static_cast<int8_t>(plan.contact[k][l]) : 0;
      for (int i = 0; i < 3; ++i) {
        out->r_W[k][3 * l + i] = l < plan.num_legs ? plan.r_W[k][l][i] : 0.0;
        out->f_W[k][3 * l + i] = l < plan.num_legs ? plan.f_W[k][l][i] : 0.0;
      }
    }
  }
  out->solve_time_ms = plan.solve_time_s * 1e3;
  out->iterations = plan.iterations;
  out->status = static_cast<int32_t>(plan.status);  // cheetah_solve_status
  out->cost = plan.cost;
}

void StatusAccumulator::add_tick(double t, const control::ControllerTelemetry& tel) {
  if (t_first_ < 0.0) t_first_ = t;
  t_last_ = t;
  ++ticks_;
  if (tel.mode == control::Mode::kStand || tel.mode == control::Mode::kLocomotion) {
    ++balancing_ticks_;
    if (tel.fallback) ++fallback_ticks_;
  }
}

void StatusAccumulator::add_plan(double solve_ms) {
  if (plans_ < kMaxPlans) solve_ms_[plans_] = solve_ms;
  ++plans_;
}

void StatusAccumulator::build(const control::ControllerTelemetry& tel, const StatusInputs& in,
                              controller_status_t* out) {
  out->utime = in.utime;
  out->mode = static_cast<int8_t>(tel.mode);
  out->gait = gait_name(tel.gait);
  out->loop_period_us_mean = finite_or(in.loop.period_us_mean, 0.0);
  out->loop_jitter_us_max = finite_or(in.loop.jitter_us_max, 0.0);
  out->deadline_misses = in.loop.deadline_misses_total;
  // Solve rate over the controller's clock: one interval of ticks spans (ticks - 1) periods plus one.
  const double span = ticks_ > 1 ? (t_last_ - t_first_) * static_cast<double>(ticks_) / (ticks_ - 1) : 0.0;
  last_rate_hz_ = span > 0.0 ? plans_ / span : 0.0;
  out->rpc_rate_hz = last_rate_hz_;
  const int stored = std::min(plans_, kMaxPlans);
  double median = 0.0;
  if (stored > 0) {
    std::nth_element(solve_ms_.begin(), solve_ms_.begin() + stored / 2, solve_ms_.begin() + stored);
    median = solve_ms_[stored / 2];
  }
  out->solve_ms_median = finite_or(median, 0.0);
  out->fallback_fraction = balancing_ticks_ > 0 ? static_cast<double>(fallback_ticks_) / balancing_ticks_ : 0.0;
  out->rpc_failures = in.rpc_failures;
  out->can_timeouts = in.can_timeouts;
  for (int l = 0; l < 4; ++l) out->leg_ok[l] = in.leg_ok[l] ? 1 : 0;
  out->bad_messages = in.bad_messages;
  out->operator_messages = in.operator_messages;
  out->operator_seq_gaps = in.operator_seq_gaps;
  out->message = in.message;
  t_first_ = t_last_ = -1.0;
  ticks_ = balancing_ticks_ = fallback_ticks_ = 0;
  plans_ = 0;
}

}  // namespace cheetah::ctrl_app
