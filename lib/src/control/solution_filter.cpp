#include "control/solution_filter.h"

#include <cmath>

namespace cheetah::control {

SolutionFilter::SolutionFilter(double force_tau_s, double footstep_tau_s)
    : force_tau_(force_tau_s), step_tau_(footstep_tau_s) {
  reset();
}

void SolutionFilter::reset() {
  started_ = false;
  plan_id_ = 0;
  fallback_.fill(0);
  have_step_.fill(0);
  for (auto& f : f_) f.setZero();
  for (auto& s : step_) s.setZero();
}

namespace {
double blend(double dt, double tau) { return tau > 0.0 ? 1.0 - std::exp(-dt / tau) : 1.0; }
}  // namespace

void SolutionFilter::update(const RpcPlan* plan, const FilterInput& in, LegTarget* out) {
  const double dt = started_ ? std::max(0.0, in.t - t_last_) : 0.0;
  const double a_f = started_ ? blend(dt, force_tau_) : 1.0;
  const double a_s = blend(dt, step_tau_);
  started_ = true;
  t_last_ = in.t;

  const bool new_plan = plan && plan->id != plan_id_;
  if (plan) plan_id_ = plan->id;
  const int k = plan ? plan->segment_at(in.t - plan->t_start) : -1;
  // Before the plan's start (the solve came back early) its first segment is the best guess for "now".
  const int k_now = (plan && k < 0 && in.t < plan->t_start && plan->num_segments > 0) ? 0 : k;

  for (int i = 0; i < in.num_legs && i < kPlanMaxLegs; ++i) {
    const bool stance = in.scheduled_stance[i] != 0;
    bool use_rpc = k_now >= 0 && i < plan->num_legs;
    if (use_rpc) {
      const bool plan_stance = plan->contact[k_now][i] != 0;
      if (plan_stance != stance) {
        fallback_[i] = 1;           // latched until a newer plan agrees
        ++mismatches_;
      } else if (new_plan) {
        fallback_[i] = 0;
      }
      use_rpc = !fallback_[i];
    }

    Eigen::Vector3d f_target = in.heuristic_f_W[i];
    Eigen::Vector3d step_target = in.heuristic_footstep_W[i];
    if (use_rpc) {
      f_target = plan->f_W[k_now][i];
      // The plan's footstep: the foot position of the next stance segment from now (the current one in stance).
      bool found = false;
      for (int j = k_now; j < plan->num_segments; ++j) {
        if (stance ? plan->contact[j][i] : (plan->contact[j][i] && j > k_now)) {
          step_target = plan->x[j].segment<3>(0) + plan->r_W[j][i];
          found = true;
          break;
        }
        if (stance) break;
      }
      if (!found && !stance) step_target = in.heuristic_footstep_W[i];
    }
    out[i].source = use_rpc ? PlanSource::kRpc : PlanSource::kHeuristic;

    if (!stance) {
      f_[i].setZero();
    } else {
      f_[i] += a_f * (f_target - f_[i]);
    }
    if (!have_step_[i]) {
      step_[i] = step_target;
      have_step_[i] = 1;
    } else {
      step_[i] += a_s * (step_target - step_[i]);
    }
    out[i].f_W = f_[i];
    out[i].footstep_W = step_[i];
  }
}

}  // namespace cheetah::control
