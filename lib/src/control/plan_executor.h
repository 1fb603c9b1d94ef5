// Stage 2 of a balancing tick: the plan, from request to the force and footstep each leg executes
// (thesis chapter 5).  One object owns the whole loop side of the RPC:
//   request (when the scheduler wants one: the estimate, phases, contact points and the forces applied now)
//   -> poll (the newest plan visible now)
//   -> heuristic fallback (force and footstep per leg from the same regularization heuristics the NLP uses)
//   -> asynchronous solution filter (per leg: the plan where its contact mode agrees with the schedule,
//      else the heuristics; smoothed)
//   -> plan tracking (feedback towards the plan's trajectory between solutions, or the heuristic reference
//      where no plan covers now).
// The builder context (physics, heuristics, the RPC's body model) is the solver's own, taken from the
// scheduler: the controller and the solver cannot disagree about it.  No allocation in step().
#pragma once

#include <array>
#include <memory>

#include "control/contact_stage.h"
#include "control/plan_tracking.h"
#include "control/rpc_scheduler.h"
#include "control/solution_filter.h"
#include "gait/gait_scheduler.h"
#include "rpc/problem_builder.h"

namespace cheetah::control {

struct PlanStageInput {
  double t = 0.0;
  rpc::StateVec x = rpc::StateVec::Zero();   // estimated state (NLP convention)
  const GaitDef* gait = nullptr;             // in force
  const GaitScheduler* schedule = nullptr;   // phases and times of the legs
  rpc::RpcCommand command;
  const ContactDecision* contacts = nullptr;
  const Eigen::Vector3d* p_contact_W = nullptr;  // [leg] contact points under the estimated feet
};

struct PlanStageOutput {
  const rpc::RpcPlan* plan = nullptr;  // newest visible plan (nullptr before the first)
  bool new_plan = false;               // it arrived this tick
  bool tracking = false;               // the tracker corrected the forces this tick
};

class PlanExecutor {
 public:
  // Throws std::invalid_argument without a scheduler.
  PlanExecutor(std::unique_ptr<RpcScheduler> scheduler, const rpc::RpcConfig& rpc_config,
               const PlanTrackingGains& tracking);
  ~PlanExecutor();

  // Forget the filter's state (entering a balancing mode).
  void reset() {
    filter_.reset();
    ground_t_ = -1.0;
  }
  double ground_z() const { return ground_z_; }
  void step(const PlanStageInput& in, PlanStageOutput* out);

  // Per leg: the force and footstep to execute, and where they came from.
  const LegTarget& target(int leg) const { return targets_[leg]; }
  const std::array<LegTarget, kControlMaxLegs>& targets() const { return targets_; }
  const rpc::RpcBuilderContext& context() const { return scheduler_->context(); }
  RpcScheduler& scheduler() { return *scheduler_; }
  const RpcScheduler& scheduler() const { return *scheduler_; }
  // Stops the solver (its thread may still read a request's data); idempotent.
  void stop() { scheduler_.reset(); }

 private:
  void request(const PlanStageInput& in);
  void fallback(const PlanStageInput& in);
  // The ground's height under the robot: the stance feet's contact points, low-pass filtered (thesis 3.18's
  // z_g as one height; the RPC's footsteps and body height follow it up a ramp or a step).
  void update_ground(const PlanStageInput& in);

  std::unique_ptr<RpcScheduler> scheduler_;
  SolutionFilter filter_;
  PlanTrackingGains tracking_;
  std::array<LegTarget, kControlMaxLegs> targets_{};
  std::array<Eigen::Vector3d, kControlMaxLegs> f_h_{}, step_h_{};
  rpc::StateVec x_ref_now_ = rpc::StateVec::Zero();
  double ground_z_ = 0.0, ground_t_ = -1.0;
  rpc::RpcBuilderContext ground_ctx_;  // context() with ground_z_ (the fallback's reference and footsteps)
};

}  // namespace cheetah::control
