// RPC plans on a simulated clock that may run slower or faster than the wall clock (the lockstep mode).
// The solver thread solves in the background as on the robot, but a plan becomes visible to the controller
// only when the controller's clock reaches t_request + its measured solve time (the thread's CPU time when
// the solver is built for simulated time), and the next request is made only then: the solve latency in
// controller time is the solver's own, whatever the simulation's speed or the host's load (the
// ThreadedRpcScheduler would hand a slow simulation plans "early").  A solve the thread drops (failed, or
// over the maximum solve time) frees the slot as soon as the thread's statistics show it (checked every
// 5 ms of wall time while waiting; after 10 x the maximum solve time at the latest).
#pragma once

#include <memory>

#include "control/rpc_scheduler.h"

namespace cheetah::ctrl_app {

class SimClockRpcScheduler final : public control::RpcScheduler {
 public:
  // `wait_budget_s` > 0: once the controller's clock passes the request time plus the last solve time and
  // the plan is not there, poll() waits up to this long (wall) per call for it, so the simulated clock cannot
  // run away from a solver that a loaded host starves (lockstep: the simulation waits for the controller).
  // `wall_clock_s` reads the wall (monotonic) clock in seconds; null: the monotonic clock.
  // `fixed_latency_s` >= 0: a plan applies that long after its request instead of after its solve time.
  SimClockRpcScheduler(std::unique_ptr<rpc::RpcSolverThread> thread, double max_solve_time_s,
                       double wait_budget_s = 0.0, double (*wall_clock_s)() = nullptr,
                       double fixed_latency_s = -1.0);
  bool wants_request(double t) const override;
  void request(const rpc::RpcRequest& r) override;
  const rpc::RpcPlan* poll(double t, bool* is_new) override;
  control::RpcSchedulerStats stats() const override;
  const rpc::RpcBuilderContext& context() const override { return thread_->context(); }
  rpc::RpcThreadStats thread_stats() const { return thread_->stats(); }

 private:
  bool take_arrived();

  std::unique_ptr<rpc::RpcSolverThread> thread_;
  double max_solve_time_s_, wait_budget_s_;
  double fixed_latency_s_ = -1.0;  // >= 0: plans apply this long after their request (forced latency)
  double request_t_ = 0.0, expected_solve_s_ = 0.01;
  double (*wall_)();
  bool in_flight_ = false, held_ = false, has_visible_ = false;
  double request_wall_s_ = 0.0, next_check_wall_s_ = 0.0;
  uint64_t finished_at_request_ = 0;
  std::unique_ptr<rpc::RpcPlan> held_plan_, visible_;
  uint64_t requests_ = 0, released_ = 0, abandoned_ = 0;
};

}  // namespace cheetah::ctrl_app
