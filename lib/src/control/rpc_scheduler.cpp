#include "control/rpc_scheduler.h"

#include <algorithm>
#include <chrono>

#include "rpc/ipopt_backend.h"

namespace cheetah::control {

std::unique_ptr<rpc::RpcSolverThread> make_rpc_solver(const RobotModel& model, const rpc::RpcConfig& rpc_config,
                                                      const HeuristicParams& heuristics, bool start_thread,
                                                      double body_scale, bool simulated_time,
                                                      double fixed_latency_s,
                                                      const rpc::SolveTimeModel& time_model) {
  rpc::RpcBuilderContext ctx = rpc::make_builder_context(model, rpc_config, heuristics);
  for (auto& hip : ctx.physics.hip_B) hip.head<2>() *= body_scale;
  rpc::RpcThreadOptions opt = rpc::thread_options_from_config(rpc_config);
  opt.start_thread = start_thread;
  opt.thread_cpu_clock = simulated_time;
  opt.fixed_delay_s = fixed_latency_s;
  if (simulated_time) opt.time_model = time_model;
  rpc::RpcConfig backend_config = rpc_config;
  // Simulated time: no time limit inside IPOPT (it would make results depend on the host's load); the
  // iteration limit bounds the solve and the scheduler drops plans that come too late in simulated time.
  if (simulated_time) backend_config.max_cpu_time_s = 1e6;
  auto backend = rpc::make_ipopt_backend(model.num_legs(), backend_config);
  return std::make_unique<rpc::RpcSolverThread>(std::move(ctx), std::move(backend), opt);
}

void ThreadedRpcScheduler::request(const rpc::RpcRequest& r) {
  if (thread_->request(r) == rpc::RequestResult::kAccepted) ++requests_;
}

const rpc::RpcPlan* ThreadedRpcScheduler::poll(double, bool* is_new) { return thread_->poll(is_new); }

RpcSchedulerStats ThreadedRpcScheduler::stats() const {
  const rpc::RpcThreadStats s = thread_->stats();
  RpcSchedulerStats o;
  o.requests = requests_;
  o.solves = s.published;
  o.failures = s.failures + s.internal_errors + s.build_errors + s.timeouts;
  o.last_solve_time_s = s.last_solve_time_s;
  return o;
}

std::unique_ptr<SimulatedLatencyRpcScheduler> make_simulated_latency_scheduler(
    const RobotModel& model, const rpc::RpcConfig& rpc_config, const HeuristicParams& heuristics,
    double fixed_latency_s, double rate_hz, double body_scale, const SimulatedLatencyOptions* extra,
    const rpc::SolveTimeModel& time_model) {
  SimulatedLatencyOptions lat;
  if (extra) lat = *extra;
  lat.fixed_latency_s = fixed_latency_s >= 0.0 ? fixed_latency_s : -1.0;
  lat.rate_hz = rate_hz;
  if (!extra || extra->max_latency_s < 0.0) lat.max_latency_s = rpc_config.max_solve_time_s;
  return std::make_unique<SimulatedLatencyRpcScheduler>(
      make_rpc_solver(model, rpc_config, heuristics, /*start_thread=*/false, body_scale, /*simulated_time=*/true,
                      lat.fixed_latency_s, time_model),
      lat);
}

SimulatedLatencyRpcScheduler::SimulatedLatencyRpcScheduler(std::unique_ptr<rpc::RpcSolverThread> solver,
                                                           const SimulatedLatencyOptions& opt)
    : solver_(std::move(solver)), opt_(opt), pending_(new rpc::RpcPlan), visible_(new rpc::RpcPlan) {}

namespace {
constexpr double kTimeEps = 1e-9;  // [s] a latency of exactly 1/rate or the limit is not later than it
}  // namespace

bool SimulatedLatencyRpcScheduler::wants_request(double t) const {
  // One solve in flight at a time, as with the real solver thread; the solver is free again from the tick its
  // plan is released on (request() releases it first), so that 1/rate latency gives exactly that rate.
  if (has_pending_ && t + kTimeEps < release_t_) return false;
  if (opt_.rate_hz > 0.0 && t - last_request_t_ < 1.0 / opt_.rate_hz - 1e-9) return false;
  return true;
}

void SimulatedLatencyRpcScheduler::request(const rpc::RpcRequest& r) {
  if (!wants_request(r.t)) return;
  release(r.t);
  last_request_t_ = r.t;
  ++stats_.requests;
  ++n_requests_;
  const auto t0 = std::chrono::steady_clock::now();
  const bool ok = solver_->solve_blocking(r, pending_.get());
  // The solve's own measured time (the solver's clock: CPU time when built for simulated time).
  const double solve_s = ok ? pending_->solve_time_s
                       : solver_->options().time_model.enabled()
                           ? solver_->options().time_model.seconds(0)
                           : std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  stats_.last_solve_time_s = solve_s;
  const bool spike = opt_.spike_every > 0 && n_requests_ % static_cast<uint64_t>(opt_.spike_every) == 0;
  const double latency = std::max(opt_.min_latency_s, spike                         ? opt_.spike_latency_s
                                                      : opt_.fixed_latency_s >= 0.0 ? opt_.fixed_latency_s
                                                                                    : solve_s);
  // A failed or late solve still occupies the solver for its duration: the next request waits as long.
  release_t_ = r.t + std::min(latency, opt_.max_latency_s);
  has_pending_ = true;
  if (!ok || !cheetah::rpc::solve_usable(pending_->status) || latency > opt_.max_latency_s + kTimeEps) {
    ++stats_.failures;
    pending_ok_ = false;
    return;
  }
  pending_->id = ++next_id_;
  pending_ok_ = true;
}

void SimulatedLatencyRpcScheduler::release(double t) {
  if (!has_pending_ || t + kTimeEps < release_t_) return;
  has_pending_ = false;
  if (pending_ok_) {
    std::swap(pending_, visible_);
    has_visible_ = true;
    fresh_ = true;
    ++stats_.solves;
  }
}

const rpc::RpcPlan* SimulatedLatencyRpcScheduler::poll(double t, bool* is_new) {
  release(t);
  if (is_new) *is_new = fresh_;
  fresh_ = false;
  return has_visible_ ? visible_.get() : nullptr;
}

}  // namespace cheetah::control
