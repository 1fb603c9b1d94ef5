// RPC plans released on the controller's clock after their measured latency (see sim_clock_scheduler.h).
#include "apps/controller/sim_clock_scheduler.h"

#include <utility>

#include "apps/common/clock.h"

namespace cheetah::ctrl_app {
namespace {
double monotonic_s() { return static_cast<double>(apps::monotonic_ns()) * 1e-9; }
}  // namespace

SimClockRpcScheduler::SimClockRpcScheduler(std::unique_ptr<rpc::RpcSolverThread> thread, double max_solve_time_s,
                                           double (*wall_clock_s)())
    : thread_(std::move(thread)),
      max_solve_time_s_(max_solve_time_s),
      wall_(wall_clock_s ? wall_clock_s : &monotonic_s),
      held_plan_(new rpc::RpcPlan),
      visible_(new rpc::RpcPlan) {}

bool SimClockRpcScheduler::wants_request(double) const { return !in_flight_; }

void SimClockRpcScheduler::request(const rpc::RpcRequest& r) {
  if (in_flight_) return;
  if (thread_->request(r) != rpc::RequestResult::kAccepted) return;
  in_flight_ = true;
  request_wall_s_ = wall_();
  ++requests_;
}

const rpc::RpcPlan* SimClockRpcScheduler::poll(double t, bool* is_new) {
  bool fresh = false;
  if (in_flight_ && !held_) {
    bool arrived = false;
    const rpc::RpcPlan* p = thread_->poll(&arrived);
    if (arrived && p) {
      *held_plan_ = *p;  // fixed-size copy
      held_ = true;
    } else if (wall_() - request_wall_s_ > 2.0 * max_solve_time_s_) {
      in_flight_ = false;  // dropped by the thread (too slow or failed to build)
      ++abandoned_;
    }
  }
  if (held_ && t + 1e-12 >= held_plan_->t_request + held_plan_->solve_time_s) {
    std::swap(held_plan_, visible_);
    held_ = false;
    in_flight_ = false;
    has_visible_ = true;
    fresh = true;
    ++released_;
  }
  if (is_new) *is_new = fresh;
  return has_visible_ ? visible_.get() : nullptr;
}

control::RpcSchedulerStats SimClockRpcScheduler::stats() const {
  const rpc::RpcThreadStats s = thread_->stats();
  control::RpcSchedulerStats o;
  o.requests = requests_;
  o.solves = released_;
  o.failures = s.failures + s.internal_errors + s.build_errors + s.timeouts;
  o.last_solve_ms = s.last_solve_time_s * 1e3;
  return o;
}

}  // namespace cheetah::ctrl_app
