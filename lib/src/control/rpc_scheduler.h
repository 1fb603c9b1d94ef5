// How RPC plans reach the controller.  The controller only requests and polls; the scheduler decides when a
// solve runs and when its plan becomes visible:
//  - ThreadedRpcScheduler: the real-time case.  The solver thread (rpc/solver_thread.h) solves in the
//    background on the wall clock; the newest request wins.
//  - SimulatedLatencyRpcScheduler: the in-process runner (DESIGN §3).  A solve runs synchronously when it is
//    requested, its wall time is measured, and the plan is released only when the SIMULATED clock reaches
//    t_request + latency, the latency being the solve's CPU time (the solver thread's CPU clock), a modelled
//    time from its iteration count (rpc::SolveTimeModel: no load dependence at all) or a fixed value; a forced solve rate spaces the requests.  Stability against solve rate (thesis §5.6) is reproducible this way however fast
//    or slow the host is.
#pragma once

#include <cstdint>
#include <memory>

#include "rpc/solver_thread.h"

namespace cheetah::control {

struct RpcSchedulerStats {
  uint64_t requests = 0;       // requests handed to the solver
  uint64_t solves = 0;         // plans that reached the controller
  uint64_t failures = 0;       // solves that did not reach IPOPT success
  double last_solve_time_s = 0.0;
};

class RpcScheduler {
 public:
  virtual ~RpcScheduler() = default;
  // True when the scheduler wants a new request at controller time t (the controller builds one only then).
  virtual bool wants_request(double t) const = 0;
  virtual void request(const rpc::RpcRequest& r) = 0;
  // The newest plan visible at time t (nullptr before the first); *is_new when it appeared since last poll.
  virtual const rpc::RpcPlan* poll(double t, bool* is_new) = 0;
  virtual RpcSchedulerStats stats() const = 0;
  // The solver's builder context (physics, heuristics, the RPC's body model): the controller's heuristic
  // fallback and plan tracking use this one, so the loop and the solver cannot disagree.
  virtual const rpc::RpcBuilderContext& context() const = 0;
};

// The solver factory: the RPC solver (IPOPT backend, builder context, thread options) for a robot.
// body_scale scales the RPC model's hip positions in x, y (model-inaccuracy experiments, thesis 6.3.2; 1 =
// the true robot).  simulated_time: solve times are measured on the solving thread's CPU clock and IPOPT
// gets no time limit of its own (the simulated-latency scheduler drops late plans in simulated time).
// fixed_latency_s >= 0: the delay compensation predicts by exactly that (a forced latency), which makes a
// simulated run deterministic.  The caller wraps it in a scheduler.
std::unique_ptr<rpc::RpcSolverThread> make_rpc_solver(const RobotModel& model, const rpc::RpcConfig& rpc_config,
                                                      const HeuristicParams& heuristics, bool start_thread,
                                                      double body_scale = 1.0, bool simulated_time = false,
                                                      double fixed_latency_s = -1.0,
                                                      const rpc::SolveTimeModel& time_model = {});

class ThreadedRpcScheduler final : public RpcScheduler {
 public:
  explicit ThreadedRpcScheduler(std::unique_ptr<rpc::RpcSolverThread> thread) : thread_(std::move(thread)) {}
  bool wants_request(double) const override { return true; }
  void request(const rpc::RpcRequest& r) override;
  const rpc::RpcPlan* poll(double t, bool* is_new) override;
  RpcSchedulerStats stats() const override;
  const rpc::RpcBuilderContext& context() const override { return thread_->context(); }
  rpc::RpcSolverThread& thread() { return *thread_; }

 private:
  std::unique_ptr<rpc::RpcSolverThread> thread_;
  uint64_t requests_ = 0, seen_ = 0;
};

struct SimulatedLatencyOptions {
  double fixed_latency_s = -1.0;  // < 0: use each solve's measured wall time
  double rate_hz = 0.0;           // > 0: at most this many requests per simulated second
  double min_latency_s = 0.001;   // never faster than one control tick
  double max_latency_s = 0.05;    // a solve slower than this is dropped (the heuristics carry on), thesis 5.3;
                                  // one exactly this slow is kept (the thesis' 50 ms: the lowest stable rate)
  // Solve-time spikes (thesis 6.4): every spike_every-th solve (> 0) takes spike_latency_s instead.  The delay
  // compensation still predicts the usual latency: a spike is not known in advance.
  double spike_latency_s = 0.0;
  int spike_every = 0;
};

class SimulatedLatencyRpcScheduler;
// The in-process runner's scheduler, as cheetah-run and the C API's simulated-latency mode build it (one
// place, so that a run through either reproduces the other tick for tick): the solver without a thread on the
// thread's CPU clock, plans released fixed_latency_s (>= 0) or their solve's CPU time (< 0) after their
// request, at most rate_hz requests a second (0: no limit), solves slower than the RPC file's maximum solve
// time dropped.  extra: max_latency_s < 0 takes the RPC file's maximum solve time; the spike fields as given.
std::unique_ptr<SimulatedLatencyRpcScheduler> make_simulated_latency_scheduler(
    const RobotModel& model, const rpc::RpcConfig& rpc_config, const HeuristicParams& heuristics,
    double fixed_latency_s, double rate_hz, double body_scale, const SimulatedLatencyOptions* extra = nullptr,
    const rpc::SolveTimeModel& time_model = {});

class SimulatedLatencyRpcScheduler final : public RpcScheduler {
 public:
  SimulatedLatencyRpcScheduler(std::unique_ptr<rpc::RpcSolverThread> solver, const SimulatedLatencyOptions& opt);
  bool wants_request(double t) const override;
  void request(const rpc::RpcRequest& r) override;
  const rpc::RpcPlan* poll(double t, bool* is_new) override;
  RpcSchedulerStats stats() const override { return stats_; }
  const rpc::RpcBuilderContext& context() const override { return solver_->context(); }
  const rpc::RpcSolverThread& solver() const { return *solver_; }

 private:
  void release(double t);  // the pending plan becomes visible once t reaches its release time

  std::unique_ptr<rpc::RpcSolverThread> solver_;
  SimulatedLatencyOptions opt_;
  std::unique_ptr<rpc::RpcPlan> pending_, visible_;
  bool has_pending_ = false, pending_ok_ = false, has_visible_ = false, fresh_ = false;
  uint64_t next_id_ = 0, n_requests_ = 0;
  double release_t_ = 0.0;
  double last_request_t_ = -1e9;
  RpcSchedulerStats stats_;
};

}  // namespace cheetah::control
