// The RPC solver thread (thesis chapter 5).  The control loop calls request() with the current estimate,
// command and phases; it returns at once (a short try_lock and a copy of fixed-size data, no allocation).
// The worker predicts the state and phases forward by the filtered solve time (5.1-5.3), builds the problem
// (Algorithm 1 and the heuristics), warm-starts from the previous solution shifted in time plus the
// heuristic guess, solves, and publishes the plan through a triple buffer; poll() returns the newest plan
// with its timestamps (again only a try_lock and an index swap).  A solve that takes longer than the
// maximum solve time is dropped and counted: the control loop's solution filter keeps executing the
// heuristics.  Every solve is counted by its solve status (and IPOPT's code).  Destruction stops the worker and joins it (after
// the solve in progress, which IPOPT's own time limit bounds).
#pragma once

#include <array>
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "rpc/delay_compensation.h"
#include "rpc/problem_builder.h"
#include "rpc/rpc_plan.h"
#include "rpc/solver_backend.h"
#include "rpc/warm_start.h"

namespace cheetah::rpc {

// Everything one solve needs, fixed size.
struct RpcRequest {
  double t = 0.0;                                   // controller time [s]
  StateVec x_hat = StateVec::Zero();                // estimated state now
  GaitDef gait;                                     // by value: nothing the caller owns crosses threads
  int num_legs = 0;
  std::array<double, kPlanMaxLegs> leg_phase{};     // scheduled leg phases now
  std::array<Eigen::Vector3d, kPlanMaxLegs> p_foot_W{};
  std::array<uint8_t, kPlanMaxLegs> foot_in_contact{};
  std::array<uint8_t, kPlanMaxLegs> foot_late{};    // late contact: no force in the first segment
  std::array<Eigen::Vector3d, kPlanMaxLegs> f_applied_W{};  // forces being applied now (for the prediction)
  RpcCommand command;
  double ground_z = 0.0;
  TrackingGains feedback;  // the loop's plan tracking between solutions (the prediction models it)
};

enum class RequestResult { kAccepted, kBusy, kInvalid, kStopped };

// IPOPT ApplicationReturnStatus values the statistics count separately, as the detail beside the library's
// SolveStatus (others go to the last slot).
constexpr std::array<int, 20> kIpoptStatusCodes = {0,  1,  2,  3,   4,   5,    6,   -1,  -2,  -3,
                                                   -4, -5, -10, -11, -12, -13, -100, -101, -102, -199};
constexpr int kNumStatusSlots = static_cast<int>(kIpoptStatusCodes.size()) + 1;
int ipopt_status_slot(int ipopt_status);

struct RpcThreadStats {
  uint64_t requests_accepted = 0;
  uint64_t requests_busy = 0;        // refused because the slot was being read (try again next tick)
  uint64_t requests_invalid = 0;     // refused: non-finite or inconsistent
  uint64_t requests_superseded = 0;  // overwritten by a newer request before the worker took them
  uint64_t solves = 0;               // solver calls
  uint64_t successes = 0;            // solve_usable(status): success or acceptable
  uint64_t failures = 0;             // any other status
  uint64_t internal_errors = 0;      // the backend returned false
  uint64_t build_errors = 0;         // the problem could not be built from the request
  uint64_t timeouts = 0;             // solved, but later than the maximum solve time: dropped
  uint64_t published = 0;
  double last_solve_time_s = 0.0;
  double max_solve_time_seen_s = 0.0;
  double filtered_solve_time_s = 0.0;  // the delay compensation's dt_bar
  std::array<uint64_t, kNumSolveStatus> status_counts{};         // by SolveStatus value
  std::array<uint64_t, kNumStatusSlots> ipopt_status_counts{};   // by ipopt_status_slot(ipopt_status)
};

// A solve's time from its IPOPT iteration count instead of a clock: base_s + iterations x per_iteration_s.
// In simulated time this makes a run's plan latencies independent of what else runs on the host (sweeps run
// jobs side by side; DESIGN §3); the constants are calibrated once on a quiet machine (docs/rpc.md).
// Off while per_iteration_s < 0.
struct SolveTimeModel {
  double base_s = 0.0;
  double per_iteration_s = -1.0;
  bool enabled() const { return per_iteration_s >= 0.0; }
  double seconds(int iterations) const { return base_s + per_iteration_s * iterations; }
};

struct RpcThreadOptions {
  double max_solve_time_s = 0.05;
  bool delay_compensation = true;
  double solve_time_filter_alpha = 0.2;
  double solve_time_initial_s = 0.01;
  bool start_thread = true;          // false: only solve_blocking() is used
  // Measure solve times with the solving thread's CPU clock instead of the wall clock.  For simulated time
  // (cheetah-run): the solve time then does not depend on how loaded the host is.
  bool thread_cpu_clock = false;
  // >= 0: the delay compensation predicts by this fixed delay instead of the filtered measured solve time
  // (a forced latency in simulated time: the run is then deterministic).
  double fixed_delay_s = -1.0;
  // A solve-time model instead of the clock (simulated time, sweeps; see SolveTimeModel).
  SolveTimeModel time_model;
};

// Options from the RPC config file.
RpcThreadOptions thread_options_from_config(const RpcConfig& config);

class RpcSolverThread {
 public:
  RpcSolverThread(RpcBuilderContext context, std::unique_ptr<RpcSolverBackend> backend, const RpcThreadOptions& options);
  ~RpcSolverThread();
  RpcSolverThread(const RpcSolverThread&) = delete;
  RpcSolverThread& operator=(const RpcSolverThread&) = delete;

  // Control thread: hands a request to the worker; never blocks.  A pending request not yet taken is
  // replaced (the newest state wins).
  RequestResult request(const RpcRequest& r);
  // Control thread: the newest published plan (nullptr before the first); *is_new tells whether it arrived
  // since the previous poll.  The plan stays valid and unchanged until the next poll().
  const RpcPlan* poll(bool* is_new = nullptr);

  // Solves in the caller's thread (serialized with the worker).  Returns false when the request is invalid,
  // the problem cannot be built or the backend failed internally; *out gets the plan otherwise (look at its
  // status).  The timeout does not apply.
  bool solve_blocking(const RpcRequest& r, RpcPlan* out);

  RpcThreadStats stats() const;  // takes a short lock; not for every control tick
  // The builder context every solve uses (immutable after construction: safe to read from any thread).
  const RpcBuilderContext& context() const { return ctx_; }
  const RpcThreadOptions& options() const { return options_; }
  const std::string& last_error() const;  // of the last failed solve_blocking (caller's thread only)
  void stop();                   // idempotent; also done by the destructor
  bool running() const { return worker_.joinable(); }

 private:
  void run();
  // The pipeline of one solve; returns 0 ok, 1 build error, 2 internal error.  Holds core_mu_.
  int solve_one(const RpcRequest& r, RpcPlan* out, double* solve_time_s, std::string* error);
  static bool valid(const RpcRequest& r, int num_legs);

  RpcBuilderContext ctx_;
  std::unique_ptr<RpcSolverBackend> backend_;
  RpcThreadOptions options_;

  // Request slot.
  std::mutex req_mu_;
  std::condition_variable req_cv_;
  RpcRequest pending_;
  bool has_pending_ = false;
  bool stop_ = false;
  std::atomic<uint64_t> n_accepted_{0}, n_busy_{0}, n_invalid_{0}, n_superseded_{0};

  // Solver state (worker or solve_blocking, under core_mu_).
  std::mutex core_mu_;
  SolveTimeFilter solve_time_;
  RpcProblem problem_;
  Segmentation segmentation_;
  RpcSolution guess_, solution_;
  PreviousSolve previous_;
  RpcRequest local_;
  std::string sync_error_;

  // Triple buffer of plans: back_ is the worker's, front_ the control thread's, middle_ the exchanged one.
  std::mutex pub_mu_;
  std::unique_ptr<std::array<RpcPlan, 3>> slots_;
  int back_ = 0, middle_ = 1, front_ = 2;
  bool fresh_ = false;
  uint64_t next_id_ = 1;

  mutable std::mutex stats_mu_;
  RpcThreadStats stats_;

  std::thread worker_;
};

}  // namespace cheetah::rpc
