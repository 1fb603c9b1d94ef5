// RPC plans released on the controller's clock after their measured latency (see sim_clock_scheduler.h).
#include "apps/controller/sim_clock_scheduler.h"

#include <time.h>

#include <utility>

#include "apps/common/clock.h"

namespace cheetah::ctrl_app {
namespace {
double monotonic_s() { return static_cast<double>(apps::monotonic_ns()) * 1e-9; }
constexpr double kCheckPeriodS = 0.005;  // thread statistics take a lock: not every tick
uint64_t finished_solves(const rpc::RpcThreadStats& s) {
  return s.published + s.timeouts + s.failures + s.internal_errors + s.build_errors;
}
}  // namespace

SimClockRpcScheduler::SimClockRpcScheduler(std::unique_ptr<rpc::RpcSolverThread> thread, double max_solve_time_s,
                                           double wait_budget_s, double (*wall_clock_s)(), double fixed_latency_s)
    : thread_(std::move(thread)),
      max_solve_time_s_(max_solve_time_s),
      wait_budget_s_(wait_budget_s),
      fixed_latency_s_(fixed_latency_s),
      wall_(wall_clock_s ? wall_clock_s : &monotonic_s),
      held_plan_(new rpc::RpcPlan),
      visible_(new rpc::RpcPlan) {}

bool SimClockRpcScheduler::wants_request(double) const { return !in_flight_; }

void SimClockRpcScheduler::request(const rpc::RpcRequest& r) {
  if (in_flight_) return;
  if (thread_->request(r) != rpc::RequestResult::kAccepted) return;
  in_flight_ = true;
  request_t_ = r.t;
  request_wall_s_ = wall_();
  next_check_wall_s_ = request_wall_s_ + kCheckPeriodS;
  finished_at_request_ = finished_solves(thread_->stats());
  ++requests_;
}

bool SimClockRpcScheduler::take_arrived() {
  bool arrived = false;
  const rpc::RpcPlan* p = thread_->poll(&arrived);
  if (!arrived || !p) return false;
  *held_plan_ = *p;  // fixed-size copy
  held_ = true;
  expected_solve_s_ = fixed_latency_s_ >= 0.0 ? fixed_latency_s_ : p->solve_time_s;
  return true;
}

const rpc::RpcPlan* SimClockRpcScheduler::poll(double t, bool* is_new) {
  bool fresh = false;
  if (in_flight_ && !held_ && !take_arrived() && wait_budget_s_ > 0.0 && t >= request_t_ + expected_solve_s_) {
    // The controller's clock has passed the expected solve time but the solver (short of CPU on a loaded
    // host) has not finished: slow the clock down by waiting a little instead of running on without it.
    const double until = wall_() + wait_budget_s_;
    while (wall_() < until && !take_arrived()) {
      const timespec pause{0, 200000};  // 0.2 ms
      nanosleep(&pause, nullptr);
      if (finished_solves(thread_->stats()) > finished_at_request_) break;
    }
  }
  if (in_flight_ && !held_ && !take_arrived() && wall_() >= next_check_wall_s_) {
    // The thread publishes only good, timely plans: a solve that ended without one frees the slot.
    next_check_wall_s_ = wall_() + kCheckPeriodS;
    if (finished_solves(thread_->stats()) > finished_at_request_ ||
        wall_() - request_wall_s_ > 10.0 * max_solve_time_s_) {
      in_flight_ = false;
      ++abandoned_;
    }
  }
  if (held_ && t + 1e-12 >= held_plan_->t_request + (fixed_latency_s_ >= 0.0 ? fixed_latency_s_
                                                                                : held_plan_->solve_time_s)) {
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
  o.last_solve_time_s = s.last_solve_time_s;
  return o;
}

}  // namespace cheetah::ctrl_app
