// The solver thread against a scripted solver backend (the NLP itself is tested on its own).
#include <gtest/gtest.h>

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <thread>

#include "control/rpc_scheduler.h"
#include "control/solution_filter.h"
#include "rpc/solver_thread.h"

using namespace cheetah;
using namespace cheetah::rpc;
using namespace cheetah::control;

namespace {

// A backend whose behaviour the test scripts: it returns the warm start as the solution with a chosen
// status, can hold every solve at a gate until the test opens it, can take a fixed extra time, and records
// the last problem it saw.
class ScriptedBackend : public RpcSolverBackend {
 public:
  struct Shared {
    std::mutex mu;
    std::condition_variable cv;
    bool gate_closed = false;
    int entered = 0;
    int status = 0;  // the IPOPT code the scripted backend reports
    bool internal_error = false;
    double extra_time_s = 0.0;
    RpcProblem last_problem;
    RpcSolution last_warm;
  };
  explicit ScriptedBackend(std::shared_ptr<Shared> s) : s_(std::move(s)) {}
  bool solve(const RpcProblem& problem, const RpcSolution* warm, RpcSolution* out) override {
    std::unique_lock<std::mutex> lk(s_->mu);
    ++s_->entered;
    s_->cv.notify_all();
    s_->cv.wait(lk, [&] { return !s_->gate_closed; });
    s_->last_problem = problem;
    if (warm) s_->last_warm = *warm;
    const double extra = s_->extra_time_s;
    const int status = s_->status;
    const bool fail = s_->internal_error;
    lk.unlock();
    if (extra > 0.0) std::this_thread::sleep_for(std::chrono::duration<double>(extra));
    if (fail) {
      error_ = "scripted failure";
      return false;
    }
    *out = *warm;
    out->status = solve_status_from_ipopt(status);  // as the IPOPT backend does
    out->ipopt_status = status;
    out->iterations = 7;
    return true;
  }
  const std::string& last_error() const override { return error_; }

 private:
  std::shared_ptr<Shared> s_;
  std::string error_;
};

RpcBuilderContext context() {
  return make_builder_context(load_robot_model("config/robots/mini_cheetah.yaml"), load_rpc_config("config/rpc/rpc.yaml"),
                              load_heuristic_params("config/heuristics/mini_cheetah.yaml"));
}

RpcRequest request_at(const RpcBuilderContext& ctx, double t, const std::string& gait = "trot") {
  RpcRequest r;
  r.t = t;
  r.gait = *find_gait(gait);
  r.num_legs = 4;
  r.x_hat[2] = 0.29;
  const auto ph = leg_phases(r.gait, 0.1);
  for (int i = 0; i < 4; ++i) {
    r.leg_phase[i] = ph[i];
    r.p_foot_W[i] = Eigen::Vector3d(ctx.physics.hip_B[i].x(), ctx.physics.hip_B[i].y(), 0.0);
    r.foot_in_contact[i] = scheduled_stance(r.gait, ph[i]);
    r.f_applied_W[i] = r.foot_in_contact[i] ? Eigen::Vector3d(0, 0, 9.0 * 9.81 / 2) : Eigen::Vector3d::Zero();
  }
  return r;
}

// request() refuses with kBusy while the worker holds the request slot for an instant (the control loop
// tries again next tick); a test that needs its request taken does the same.
RequestResult submit(RpcSolverThread& thread, const RpcRequest& r) {
  RequestResult res = thread.request(r);
  for (int i = 0; i < 100000 && res == RequestResult::kBusy; ++i) {
    std::this_thread::yield();
    res = thread.request(r);
  }
  return res;
}

// Waits (sleeping, bounded) until pred holds; a hang guard, not a timing assertion.
template <class Pred>
bool eventually(Pred pred) {
  for (int i = 0; i < 20000; ++i) {  // 20 s at least: generous for ThreadSanitizer on a loaded machine
    if (pred()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return pred();
}

struct Rig {
  std::shared_ptr<ScriptedBackend::Shared> s = std::make_shared<ScriptedBackend::Shared>();
  RpcBuilderContext ctx = context();
  std::unique_ptr<RpcSolverThread> thread;
  explicit Rig(RpcThreadOptions o = {}) {
    thread = std::make_unique<RpcSolverThread>(ctx, std::make_unique<ScriptedBackend>(s), o);
  }
  void close_gate() {
    std::lock_guard<std::mutex> lk(s->mu);
    s->gate_closed = true;
  }
  void open_gate() {
    {
      std::lock_guard<std::mutex> lk(s->mu);
      s->gate_closed = false;
    }
    s->cv.notify_all();
  }
  void wait_entered(int n) {
    std::unique_lock<std::mutex> lk(s->mu);
    s->cv.wait(lk, [&] { return s->entered >= n; });
  }
};

}  // namespace

TEST(SolverThread, RequestReturnsWhileTheSolverIsBusy) {
  Rig rig;
  rig.close_gate();
  EXPECT_EQ(submit(*rig.thread, request_at(rig.ctx, 1.0)), RequestResult::kAccepted);
  rig.wait_entered(1);  // the worker is inside the solve and cannot leave it
  // request() and poll() still return: neither waits for the solver.
  EXPECT_EQ(submit(*rig.thread, request_at(rig.ctx, 1.001)), RequestResult::kAccepted);
  bool is_new = true;
  EXPECT_EQ(rig.thread->poll(&is_new), nullptr);
  EXPECT_FALSE(is_new);
  rig.open_gate();
  ASSERT_TRUE(eventually([&] { return rig.thread->stats().published >= 2; }));
}

TEST(SolverThread, PollGivesTheNewestPlanWithItsTimestamps) {
  Rig rig;
  rig.close_gate();
  submit(*rig.thread, request_at(rig.ctx, 1.0));
  rig.wait_entered(1);
  submit(*rig.thread, request_at(rig.ctx, 2.0));  // superseded by the next one before the worker takes it
  submit(*rig.thread, request_at(rig.ctx, 3.0));
  rig.open_gate();
  ASSERT_TRUE(eventually([&] { return rig.thread->stats().published >= 2; }));
  bool is_new = false;
  const RpcPlan* p = rig.thread->poll(&is_new);
  ASSERT_NE(p, nullptr);
  EXPECT_TRUE(is_new);
  EXPECT_DOUBLE_EQ(p->t_request, 3.0);
  EXPECT_GT(p->t_start, p->t_request);  // delay-compensated start
  EXPECT_NEAR(p->t_start - p->t_request, p->predicted_delay_s, 1e-12);
  EXPECT_EQ(p->status, SolveStatus::kSuccess);
  EXPECT_EQ(p->ipopt_status, 0);
  EXPECT_EQ(p->iterations, 7);
  EXPECT_EQ(p->num_segments, rig.ctx.config.num_segments);
  EXPECT_EQ(p->id, 2u);
  const RpcPlan* again = rig.thread->poll(&is_new);
  EXPECT_EQ(again, p);
  EXPECT_FALSE(is_new);
  const RpcThreadStats st = rig.thread->stats();
  EXPECT_EQ(st.requests_accepted, 3u);
  EXPECT_EQ(st.requests_superseded, 1u);
  EXPECT_EQ(st.solves, 2u);
  EXPECT_EQ(st.status_counts[static_cast<int>(SolveStatus::kSuccess)], 2u);
  EXPECT_EQ(st.ipopt_status_counts[ipopt_status_slot(0)], 2u);
}

TEST(SolverThread, PredictsStateAndPhasesForwardByTheFilteredSolveTime) {
  RpcThreadOptions o;
  o.solve_time_initial_s = 0.02;
  Rig rig(o);
  RpcRequest r = request_at(rig.ctx, 5.0);
  r.x_hat[6] = 1.0;  // moving forward, weight supported: the prediction moves x by v * dt
  ASSERT_EQ(submit(*rig.thread, r), RequestResult::kAccepted);
  ASSERT_TRUE(eventually([&] { return rig.thread->stats().published >= 1; }));
  const RpcPlan* p = rig.thread->poll();
  ASSERT_NE(p, nullptr);
  EXPECT_DOUBLE_EQ(p->predicted_delay_s, 0.02);
  std::lock_guard<std::mutex> lk(rig.s->mu);
  const RpcProblem& prob = rig.s->last_problem;
  // The same prediction computed here (no plan yet: the held inputs, through the schedule's contact changes).
  AppliedInputs u{4, r.f_applied_W.data(), r.p_foot_W.data(), r.foot_in_contact.data()};
  const StateVec x0 =
      predict_state_scheduled(r.x_hat, u, nullptr, r.t, r.gait, r.leg_phase.data(), rig.ctx.physics, 0.02);
  EXPECT_LT((prob.x0 - x0).norm(), 1e-12);
  EXPECT_NEAR(prob.x0[0], 0.02, 1e-3);
  // Phases 0.1 + 0.02 / 0.5 = 0.14 into the trot: the first mode lasts (0.5 - 0.14) * 0.5 = 0.18 s.
  const Segmentation seg = segment_horizon(r.gait, leg_phases(r.gait, 0.14), rig.ctx.config.dt_nominal_s,
                                           rig.ctx.config.num_segments);
  ASSERT_EQ(prob.dt.size(), seg.dt.size());
  for (size_t k = 0; k < seg.dt.size(); ++k) EXPECT_NEAR(prob.dt[k], seg.dt[k], 1e-12);
  EXPECT_NEAR(prob.dt[0], 0.045, 1e-12);
}

TEST(SolverThread, LateSolutionsAreDroppedAndCounted) {
  RpcThreadOptions o;
  o.max_solve_time_s = 0.005;
  Rig rig(o);
  rig.s->extra_time_s = 0.05;  // ten times the limit
  submit(*rig.thread, request_at(rig.ctx, 1.0));
  ASSERT_TRUE(eventually([&] { return rig.thread->stats().solves >= 1; }));
  ASSERT_TRUE(eventually([&] { return rig.thread->stats().timeouts >= 1; }));
  EXPECT_EQ(rig.thread->poll(), nullptr);  // nothing published: the heuristics carry on
  EXPECT_EQ(rig.thread->stats().published, 0u);
  EXPECT_GE(rig.thread->stats().last_solve_time_s, 0.05);
  {
    std::lock_guard<std::mutex> lk(rig.s->mu);
    rig.s->extra_time_s = 0.0;
  }
  submit(*rig.thread, request_at(rig.ctx, 2.0));
  ASSERT_TRUE(eventually([&] { return rig.thread->stats().published >= 1; }));
  ASSERT_NE(rig.thread->poll(), nullptr);
}

TEST(SolverThread, FailuresAreCountedByStatus) {
  Rig rig;
  rig.s->status = -1;  // Maximum_Iterations_Exceeded
  submit(*rig.thread, request_at(rig.ctx, 1.0));
  ASSERT_TRUE(eventually([&] { return rig.thread->stats().solves >= 1; }));
  {
    std::lock_guard<std::mutex> lk(rig.s->mu);
    rig.s->status = 2;  // Infeasible_Problem_Detected
  }
  submit(*rig.thread, request_at(rig.ctx, 2.0));
  ASSERT_TRUE(eventually([&] { return rig.thread->stats().solves >= 2; }));
  {
    std::lock_guard<std::mutex> lk(rig.s->mu);
    rig.s->internal_error = true;
  }
  submit(*rig.thread, request_at(rig.ctx, 3.0));
  ASSERT_TRUE(eventually([&] { return rig.thread->stats().solves >= 3; }));
  const RpcThreadStats st = rig.thread->stats();
  EXPECT_EQ(st.failures, 2u);
  EXPECT_EQ(st.internal_errors, 1u);
  EXPECT_EQ(st.successes, 0u);
  EXPECT_EQ(st.status_counts[static_cast<int>(SolveStatus::kMaxIterations)], 1u);
  EXPECT_EQ(st.status_counts[static_cast<int>(SolveStatus::kInfeasible)], 1u);
  EXPECT_EQ(st.ipopt_status_counts[ipopt_status_slot(-1)], 1u);
  EXPECT_EQ(st.ipopt_status_counts[ipopt_status_slot(2)], 1u);
  EXPECT_EQ(st.published, 0u);
  EXPECT_EQ(rig.thread->poll(), nullptr);
  EXPECT_STREQ(ipopt_status_name(-1), "Maximum_Iterations_Exceeded");
  EXPECT_EQ(ipopt_status_slot(12345), kNumStatusSlots - 1);
}

TEST(SolverThread, InvalidRequestsAreRefused) {
  Rig rig;
  RpcRequest r = request_at(rig.ctx, 1.0);
  r.x_hat[3] = NAN;
  EXPECT_EQ(rig.thread->request(r), RequestResult::kInvalid);
  r = request_at(rig.ctx, 1.0);
  r.gait = GaitDef{};  // no gait: no legs
  EXPECT_EQ(rig.thread->request(r), RequestResult::kInvalid);
  r = request_at(rig.ctx, 1.0);
  r.gait.offset[1] = NAN;
  EXPECT_EQ(rig.thread->request(r), RequestResult::kInvalid);
  r = request_at(rig.ctx, 1.0);
  r.gait.switching_phase = 0.0;
  EXPECT_EQ(rig.thread->request(r), RequestResult::kInvalid);
  r = request_at(rig.ctx, 1.0);
  r.num_legs = 3;
  EXPECT_EQ(rig.thread->request(r), RequestResult::kInvalid);
  EXPECT_EQ(rig.thread->stats().requests_invalid, 5u);
}

TEST(SolverThread, WarmStartComesFromThePreviousSolution) {
  Rig rig;
  submit(*rig.thread, request_at(rig.ctx, 1.0));
  ASSERT_TRUE(eventually([&] { return rig.thread->stats().published >= 1; }));
  RpcRequest r = request_at(rig.ctx, 1.02);
  submit(*rig.thread, r);
  ASSERT_TRUE(eventually([&] { return rig.thread->stats().published >= 2; }));
  std::lock_guard<std::mutex> lk(rig.s->mu);
  ASSERT_EQ(rig.s->last_warm.x.size(), rig.s->last_problem.dt.size() + 1);
  EXPECT_EQ((rig.s->last_warm.x[0] - rig.s->last_problem.x0).norm(), 0.0);
}

TEST(SolverThread, ShutdownIsCleanInEveryState) {
  {  // idle
    Rig rig;
    rig.thread.reset();
  }
  {  // a solve in progress and a request queued behind it
    Rig rig;
    rig.close_gate();
    submit(*rig.thread, request_at(rig.ctx, 1.0));
    rig.wait_entered(1);
    submit(*rig.thread, request_at(rig.ctx, 2.0));
    std::thread opener([&] {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      rig.open_gate();
    });
    rig.thread->stop();  // waits for the solve in progress, drops the queued request
    opener.join();
    EXPECT_FALSE(rig.thread->running());
    EXPECT_EQ(rig.thread->stats().solves, 1u);
    EXPECT_EQ(rig.thread->request(request_at(rig.ctx, 3.0)), RequestResult::kStopped);
    rig.thread->stop();  // idempotent
    rig.thread.reset();
  }
}

TEST(SolverThread, BlockingSolveInTheCallersThread) {
  RpcThreadOptions o;
  o.start_thread = false;
  Rig rig(o);
  RpcPlan plan;
  ASSERT_TRUE(rig.thread->solve_blocking(request_at(rig.ctx, 1.0), &plan)) << rig.thread->last_error();
  EXPECT_EQ(plan.status, SolveStatus::kSuccess);
  EXPECT_EQ(plan.num_legs, 4);
  EXPECT_EQ(rig.thread->request(request_at(rig.ctx, 1.0)), RequestResult::kStopped);
  RpcRequest bad = request_at(rig.ctx, 1.0);
  bad.command.height_des = NAN;
  EXPECT_FALSE(rig.thread->solve_blocking(bad, &plan));
  EXPECT_FALSE(rig.thread->last_error().empty());
}

TEST(SolverThread, ControlLoopAndWorkerTogether) {
  // A 1 kHz-like loop for 300 ticks: request every tick, poll every tick, run the solution filter.  Used by the
  // ThreadSanitizer build to look for races between the two threads.
  Rig rig;
  SolutionFilter filter(0.01, 0.02);
  uint64_t last_id = 0;
  int new_plans = 0;
  for (int tick = 0; tick < 300; ++tick) {
    const double t = 0.001 * tick;
    rig.thread->request(request_at(rig.ctx, t));
    bool is_new = false;
    const RpcPlan* p = rig.thread->poll(&is_new);
    if (p) {
      EXPECT_GE(p->id, last_id);
      last_id = p->id;
      new_plans += is_new;
      uint8_t sched[4];
      Eigen::Vector3d hf[4], hs[4];
      for (int i = 0; i < 4; ++i) {
        sched[i] = p->contact[0][i];
        hf[i] = Eigen::Vector3d(0, 0, 40);
        hs[i] = Eigen::Vector3d::Zero();
      }
      FilterInput in{t, 4, sched, hf, hs};
      LegTarget out[4];
      filter.update(p, in, out);
      for (auto& c : out) EXPECT_TRUE(c.f_W.allFinite());
    }
    std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
  EXPECT_TRUE(eventually([&] { return rig.thread->stats().published >= 1; }));
  const RpcThreadStats st = rig.thread->stats();
  EXPECT_EQ(st.requests_accepted + st.requests_busy, 300u);
  EXPECT_EQ(st.internal_errors + st.build_errors, 0u);
}

// The one mapping from IPOPT's codes: only Solve_Succeeded and Solved_To_Acceptable_Level are usable, every
// code IPOPT 3.11 defines has its class, and a code it does not define is an internal error.
TEST(SolveStatus, MappingFromIpoptAndUsability) {
  for (int code : kIpoptStatusCodes) {
    const SolveStatus s = solve_status_from_ipopt(code);
    EXPECT_EQ(solve_usable(s), code == 0 || code == 1) << code;
    EXPECT_NE(s, SolveStatus::kNotSolved) << code;
    EXPECT_STRNE(ipopt_status_name(code), "Other") << code;
  }
  EXPECT_EQ(solve_status_from_ipopt(0), SolveStatus::kSuccess);
  EXPECT_EQ(solve_status_from_ipopt(1), SolveStatus::kAcceptable);
  EXPECT_EQ(solve_status_from_ipopt(-1), SolveStatus::kMaxIterations);
  EXPECT_EQ(solve_status_from_ipopt(-4), SolveStatus::kTimeLimit);
  EXPECT_EQ(solve_status_from_ipopt(2), SolveStatus::kInfeasible);
  EXPECT_EQ(solve_status_from_ipopt(-2), SolveStatus::kInfeasible);
  EXPECT_EQ(solve_status_from_ipopt(3), SolveStatus::kNumerical);
  EXPECT_EQ(solve_status_from_ipopt(-13), SolveStatus::kNumerical);
  EXPECT_EQ(solve_status_from_ipopt(-11), SolveStatus::kInvalidInput);
  EXPECT_EQ(solve_status_from_ipopt(-12), SolveStatus::kInternalError);
  EXPECT_EQ(solve_status_from_ipopt(-199), SolveStatus::kInternalError);
  EXPECT_EQ(solve_status_from_ipopt(-5), SolveStatus::kTimeLimit);  // IPOPT 3.14's wall-time limit
  EXPECT_EQ(solve_status_from_ipopt(42), SolveStatus::kInternalError);
  EXPECT_STREQ(ipopt_status_name(42), "Other");
  EXPECT_STREQ(solve_status_name(SolveStatus::kTimeLimit), "time_limit");
  EXPECT_FALSE(solve_usable(SolveStatus::kNotSolved));
  RpcPlan fresh;
  EXPECT_EQ(fresh.status, SolveStatus::kNotSolved);
  EXPECT_EQ(fresh.ipopt_status, kNoIpoptStatus);
}

namespace {
// The in-process runner's scheduler on the scripted backend, ticked at 1 kHz for `seconds`: request when it
// wants one, poll every tick; returns the request times and the arrival times of new plans.
struct LatencyRun {
  std::vector<double> requests, arrivals;
  RpcSchedulerStats stats;
};
LatencyRun run_latency(const SimulatedLatencyOptions& lat, double seconds) {
  auto s = std::make_shared<ScriptedBackend::Shared>();
  const RpcBuilderContext ctx = context();
  RpcThreadOptions o;
  o.start_thread = false;
  o.fixed_delay_s = lat.fixed_latency_s;
  SimulatedLatencyRpcScheduler sched(
      std::make_unique<RpcSolverThread>(ctx, std::make_unique<ScriptedBackend>(s), o), lat);
  LatencyRun run;
  for (int k = 0; k <= static_cast<int>(std::lround(seconds * 1000)); ++k) {
    const double t = k * 1e-3;
    if (sched.wants_request(t)) {
      run.requests.push_back(t);
      sched.request(request_at(ctx, t));
    }
    bool fresh = false;
    const RpcPlan* p = sched.poll(t, &fresh);
    if (fresh) {
      EXPECT_NE(p, nullptr);
      run.arrivals.push_back(t);
    }
  }
  run.stats = sched.stats();
  return run;
}
}  // namespace

TEST(SimulatedLatencyScheduler, APlanOnePeriodLateGivesThatRateAndIsKeptAtTheLimit) {
  SimulatedLatencyOptions lat;
  lat.fixed_latency_s = 1.0 / 20.0;  // 50 ms: the thesis' maximum solve time, which it keeps
  lat.rate_hz = 20.0;
  lat.max_latency_s = 0.05;
  const LatencyRun run = run_latency(lat, 1.0);
  // A request on the tick each plan arrives: exactly 20 a second, each plan 50 ms after its request.
  ASSERT_EQ(run.requests.size(), 21u);
  for (size_t i = 0; i < run.requests.size(); ++i) EXPECT_NEAR(run.requests[i], 0.05 * i, 1e-9);
  ASSERT_EQ(run.arrivals.size(), 20u);
  for (size_t i = 0; i < run.arrivals.size(); ++i) EXPECT_NEAR(run.arrivals[i], run.requests[i] + 0.05, 1e-9);
  EXPECT_EQ(run.stats.failures, 0u);
}

TEST(SimulatedLatencyScheduler, PlansLaterThanTheLimitAreDropped) {
  SimulatedLatencyOptions lat;
  lat.fixed_latency_s = 1.0 / 15.0;  // 67 ms > 50 ms
  lat.rate_hz = 15.0;
  lat.max_latency_s = 0.05;
  const LatencyRun run = run_latency(lat, 1.0);
  EXPECT_TRUE(run.arrivals.empty());
  EXPECT_EQ(run.stats.failures, run.stats.requests);
  // Lifting the limit keeps them.
  lat.max_latency_s = 0.1;
  const LatencyRun lifted = run_latency(lat, 1.0);
  EXPECT_EQ(lifted.arrivals.size() + 1, lifted.requests.size());  // all but the one still in flight
  EXPECT_EQ(lifted.stats.failures, 0u);
}

TEST(SimulatedLatencyScheduler, EveryNthSolveSpikes) {
  SimulatedLatencyOptions lat;
  lat.fixed_latency_s = 0.008;
  lat.rate_hz = 100.0;
  lat.spike_latency_s = 0.02;
  lat.spike_every = 4;
  const LatencyRun run = run_latency(lat, 0.2);
  ASSERT_GE(run.arrivals.size(), 8u);
  // Requests 4, 8, ... (counted from 1) apply 20 ms after their request, the others 8 ms.
  for (size_t i = 0; i < run.arrivals.size(); ++i)
    EXPECT_NEAR(run.arrivals[i] - run.requests[i], (i + 1) % 4 == 0 ? 0.02 : 0.008, 1e-9) << i;
  // A spike holds the solver: the next request waits for its plan.
  EXPECT_NEAR(run.requests[4] - run.requests[3], 0.02, 1e-9);
}
