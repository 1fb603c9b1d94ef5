#include "control/plan_executor.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "heuristics/heuristics.h"

namespace cheetah::control {

PlanExecutor::PlanExecutor(std::unique_ptr<RpcScheduler> scheduler, const rpc::RpcConfig& rpc_config,
                           const PlanTrackingGains& tracking)
    : scheduler_(std::move(scheduler)),
      filter_(rpc_config.force_smoothing_tau_s, rpc_config.footstep_smoothing_tau_s),
      tracking_(tracking) {
  if (!scheduler_) throw std::invalid_argument("the plan executor needs an RPC scheduler");
  ground_ctx_ = scheduler_->context();
  ground_z_ = ground_ctx_.physics.ground_z;
}

PlanExecutor::~PlanExecutor() = default;

void PlanExecutor::request(const PlanStageInput& in) {
  const ContactDecision& c = *in.contacts;
  rpc::RpcRequest r;
  r.t = in.t;
  r.x_hat = in.x;
  r.gait = *in.gait;
  r.num_legs = c.num_legs;
  for (int i = 0; i < c.num_legs; ++i) {
    r.leg_phase[i] = in.schedule->leg(i).phase;
    r.p_foot_W[i] = in.p_contact_W[i];
    r.foot_in_contact[i] = c.stance[i];
    r.foot_late[i] = c.late[i];
    r.f_applied_W[i] = c.stance[i] ? targets_[i].f_W : Eigen::Vector3d::Zero();
  }
  r.command = in.command;
  r.ground_z = ground_z_;
  r.feedback = tracking_;
  scheduler_->request(r);
}

// Heuristic force and footstep per leg: the fallback of the asynchronous filter (thesis 5.5).
void PlanExecutor::update_ground(const PlanStageInput& in) {
  constexpr double kTau = 0.1;  // [s] a few steps' worth of smoothing, well under a gait cycle
  const ContactDecision& c = *in.contacts;
  double sum = 0.0;
  int n = 0;
  for (int i = 0; i < c.num_legs; ++i)
    if (c.stance[i] && std::isfinite(in.p_contact_W[i].z())) {
      sum += in.p_contact_W[i].z();
      ++n;
    }
  if (ground_t_ < 0.0) {
    ground_z_ = n ? sum / n : context().physics.ground_z;
  } else if (n) {
    const double a = std::min(1.0, std::max(0.0, in.t - ground_t_) / kTau);
    ground_z_ += a * (sum / n - ground_z_);
  }
  ground_t_ = in.t;
  ground_ctx_.physics.ground_z = ground_z_;
}

void PlanExecutor::fallback(const PlanStageInput& in) {
  const rpc::RpcBuilderContext& ctx = ground_ctx_;
  const ContactDecision& c = *in.contacts;
  const double phi0 = in.gait->is_static() ? 0.0 : in.schedule->overall_phase();
  x_ref_now_ = rpc::reference_state(ctx, in.x, in.command, in.gait, phi0, 0.0);
  const double xi = heuristics::gait_impulse_factor(*in.gait);
  for (int i = 0; i < c.num_legs; ++i) {
    f_h_[i] = c.stance[i] ? rpc::heuristic_force_W(ctx, x_ref_now_, xi, c.n_stance) : Eigen::Vector3d::Zero();
    // A stance leg's touchdown state is the reference now (the same call at t = 0).
    const double t_td = in.schedule->leg(i).time_remaining_s;
    const rpc::StateVec x_td =
        c.stance[i] ? x_ref_now_
                    : rpc::reference_state(ctx, in.x, in.command, in.gait, phi0, std::isfinite(t_td) ? t_td : 0.0);
    step_h_[i] = rpc::heuristic_footstep_W(ctx, i, x_td, in.x, x_ref_now_, ground_z_, in.command.step_scale,
                                           &in.command.learned);
  }
}

void PlanExecutor::step(const PlanStageInput& in, PlanStageOutput* out) {
  const ContactDecision& c = *in.contacts;
  update_ground(in);
  if (scheduler_->wants_request(in.t)) request(in);
  bool fresh = false;
  const rpc::RpcPlan* plan = scheduler_->poll(in.t, &fresh);
  out->plan = plan;
  out->new_plan = fresh;

  fallback(in);
  FilterInput fin;
  fin.t = in.t;
  fin.num_legs = c.num_legs;
  fin.scheduled_stance = c.stance.data();
  fin.heuristic_f_W = f_h_.data();
  fin.heuristic_footstep_W = step_h_.data();
  filter_.update(plan, fin, targets_.data());

  // Feedback between solutions towards the plan's trajectory, or towards the heuristic reference when no
  // plan covers now (the first ticks of balancing, a landing, dropped plans).
  out->tracking = false;
  if (!tracking_.enabled()) return;
  std::array<Eigen::Vector3d, kControlMaxLegs> f;
  for (int i = 0; i < c.num_legs; ++i) f[i] = targets_[i].f_W;
  // Before the plan's start its first segment's forces are applied, as in the filter, but there is no
  // trajectory to track yet (track_plan: knot 0 is a predicted state still ahead).
  const rpc::RpcPhysics& physics = context().physics;
  const bool on_plan = plan && (in.t < plan->t_start || plan->segment_at(in.t - plan->t_start) >= 0);
  const bool ok = on_plan ? track_plan(*plan, in.t, in.x, physics, tracking_, c.num_legs, c.stance.data(),
                                       in.p_contact_W, f.data())
                          : track_state(x_ref_now_, in.x, physics, tracking_, c.num_legs, c.stance.data(),
                                        in.p_contact_W, f.data());
  if (!ok) return;
  for (int i = 0; i < c.num_legs; ++i) targets_[i].f_W = f[i];
  out->tracking = true;
}

}  // namespace cheetah::control
