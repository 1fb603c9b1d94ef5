// RPC plans on a simulated clock that may run slower or faster than the wall clock (the lockstep mode).
// The solver thread solves in the background on the wall clock as on the robot, but a plan becomes visible
// to the controller only when the controller's clock reaches t_request + its measured wall solve time, and
// the next request is made only then: the solve latency in controller time is the real one, whatever the
// simulation's speed (the ThreadedRpcScheduler would hand a slow simulation plans "early").  A solve the
// thread drops (over the maximum solve time) frees the slot after 2 x that time on the wall clock.
#pragma once

#include <memory>

#include "control/rpc_scheduler.h"

namespace cheetah::ctrl_app {

class SimClockRpcScheduler final : public control::RpcScheduler {
 public:
  // `wall_clock_s` reads the wall (monotonic) clock in seconds; null: the monotonic clock.
  SimClockRpcScheduler(std::unique_ptr<rpc::RpcSolverThread> thread, double max_solve_time_s,
                       double (*wall_clock_s)() = nullptr);
  bool wants_request(double t) const override;
  void request(const rpc::RpcRequest& r) override;
  const rpc::RpcPlan* poll(double t, bool* is_new) override;
  control::RpcSchedulerStats stats() const override;

 private:
  std::unique_ptr<rpc::RpcSolverThread> thread_;
  double max_solve_time_s_;
  double (*wall_)();
  bool in_flight_ = false, held_ = false, has_visible_ = false;
  double request_wall_s_ = 0.0;
  std::unique_ptr<rpc::RpcPlan> held_plan_, visible_;
  uint64_t requests_ = 0, released_ = 0, abandoned_ = 0;
};

}  // namespace cheetah::ctrl_app
