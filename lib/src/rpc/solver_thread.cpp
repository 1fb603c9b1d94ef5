#include "rpc/solver_thread.h"

#include <chrono>
#include <cmath>
#include <ctime>
#include <exception>

namespace cheetah::rpc {
namespace {

// Seconds on the wall clock, or on this thread's CPU clock.
double now_s(bool thread_cpu) {
  if (thread_cpu) {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
  }
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

int ipopt_status_slot(int ipopt_status) {
  for (int i = 0; i < static_cast<int>(kIpoptStatusCodes.size()); ++i)
    if (kIpoptStatusCodes[i] == ipopt_status) return i;
  return kNumStatusSlots - 1;
}

RpcThreadOptions thread_options_from_config(const RpcConfig& c) {
  RpcThreadOptions o;
  o.max_solve_time_s = c.max_solve_time_s;
  o.solve_time_filter_alpha = c.solve_time_filter_alpha;
  o.solve_time_initial_s = c.solve_time_initial_s;
  return o;
}

RpcSolverThread::RpcSolverThread(RpcBuilderContext context, std::unique_ptr<RpcSolverBackend> backend,
                                 const RpcThreadOptions& options)
    : ctx_(std::move(context)),
      backend_(std::move(backend)),
      options_(options),
      solve_time_(options.solve_time_filter_alpha, options.solve_time_initial_s),
      slots_(std::make_unique<std::array<RpcPlan, 3>>()) {
  if (!backend_) throw std::invalid_argument("solver thread: no solver backend");
  if (static_cast<int>(ctx_.physics.hip_B.size()) > kPlanMaxLegs)
    throw std::invalid_argument("solver thread: more legs than a plan holds");
  if (ctx_.config.num_segments > kPlanMaxSegments)
    throw std::invalid_argument("solver thread: horizon.num_segments above " + std::to_string(kPlanMaxSegments));
  if (!(options_.max_solve_time_s > 0.0)) throw std::invalid_argument("solver thread: max_solve_time must be > 0");
  stats_.filtered_solve_time_s = solve_time_.value();
  if (options_.start_thread) worker_ = std::thread([this] { run(); });
}

RpcSolverThread::~RpcSolverThread() { stop(); }

void RpcSolverThread::stop() {
  {
    std::lock_guard<std::mutex> lk(req_mu_);
    stop_ = true;
  }
  req_cv_.notify_all();
  if (worker_.joinable()) worker_.join();
}

bool RpcSolverThread::valid(const RpcRequest& r, int num_legs) {
  if (r.num_legs != num_legs || r.gait.num_legs != num_legs) return false;
  if (!(r.gait.switching_phase > 0.0 && r.gait.switching_phase <= 1.0) || !(r.gait.period_s > 0.0)) return false;
  for (int i = 0; i < num_legs; ++i)
    if (!std::isfinite(r.gait.offset[i])) return false;
  if (!std::isfinite(r.t) || !r.x_hat.allFinite() || !r.command.v_des_B.allFinite() ||
      !std::isfinite(r.command.yaw_rate_des) || !std::isfinite(r.command.height_des) || !(r.command.height_des > 0.0) ||
      !std::isfinite(r.ground_z))
    return false;
  if (!r.feedback.finite()) return false;
  for (int i = 0; i < num_legs; ++i)
    if (!std::isfinite(r.leg_phase[i]) || !r.p_foot_W[i].allFinite() || !r.f_applied_W[i].allFinite()) return false;
  return true;
}

RequestResult RpcSolverThread::request(const RpcRequest& r) {
  if (!valid(r, static_cast<int>(ctx_.physics.hip_B.size()))) {
    n_invalid_.fetch_add(1, std::memory_order_relaxed);
    return RequestResult::kInvalid;
  }
  if (!req_mu_.try_lock()) {
    n_busy_.fetch_add(1, std::memory_order_relaxed);
    return RequestResult::kBusy;
  }
  if (stop_ || !worker_.joinable()) {
    req_mu_.unlock();
    return RequestResult::kStopped;
  }
  if (has_pending_) n_superseded_.fetch_add(1, std::memory_order_relaxed);
  pending_ = r;
  has_pending_ = true;
  req_mu_.unlock();
  req_cv_.notify_one();
  n_accepted_.fetch_add(1, std::memory_order_relaxed);
  return RequestResult::kAccepted;
}

const RpcPlan* RpcSolverThread::poll(bool* is_new) {
  bool got = false;
  if (pub_mu_.try_lock()) {
    if (fresh_) {
      std::swap(front_, middle_);
      fresh_ = false;
      got = true;
    }
    pub_mu_.unlock();
  }
  if (is_new) *is_new = got;
  const RpcPlan& p = (*slots_)[front_];
  return p.id ? &p : nullptr;
}

int RpcSolverThread::solve_one(const RpcRequest& r, RpcPlan* out, double* solve_time_s, std::string* error) {
  std::lock_guard<std::mutex> core(core_mu_);
  const int F = r.num_legs;
  // (5.1-5.3): predict state and phases forward by the filtered solve time (or the forced latency), with the
  // inputs the loop will apply meanwhile: the previous plan's forces through the contact changes of the
  // schedule and the loop's feedback on that plan (delay_compensation.h).
  const double delay = !options_.delay_compensation ? 0.0
                      : options_.fixed_delay_s >= 0.0 ? options_.fixed_delay_s
                                                      : solve_time_.value();
  local_ = r;
  StateVec x0 = r.x_hat;
  if (delay > 0.0) {
    AppliedInputs u;
    u.num_legs = F;
    u.f_W = r.f_applied_W.data();
    u.p_foot_W = r.p_foot_W.data();
    u.stance = r.foot_in_contact.data();
    x0 = predict_state_scheduled(r.x_hat, u, &previous_, r.t, r.gait, r.leg_phase.data(), ctx_.physics, delay,
                                 r.feedback);
    predict_phases(r.gait, delay, local_.leg_phase.data(), F);
  }
  RpcBuildInput in;
  in.x = x0;
  in.gait = &local_.gait;
  in.leg_phase.assign(local_.leg_phase.begin(), local_.leg_phase.begin() + F);
  in.p_foot_W.assign(r.p_foot_W.begin(), r.p_foot_W.begin() + F);
  in.foot_in_contact.assign(r.foot_in_contact.begin(), r.foot_in_contact.begin() + F);
  in.foot_late.assign(r.foot_late.begin(), r.foot_late.begin() + F);
  in.command = r.command;
  in.ground_z = r.ground_z;
  try {
    build_rpc_problem(ctx_, in, &problem_, &segmentation_);
  } catch (const std::exception& e) {
    *error = std::string("cannot build the RPC problem: ") + e.what();
    std::lock_guard<std::mutex> lk(stats_mu_);
    ++stats_.build_errors;
    return 1;
  }
  const double t_start = r.t + delay;
  shifted_warm_start(previous_, problem_, t_start, &guess_);

  const double t0 = now_s(options_.thread_cpu_clock);
  bool ok = false;
  try {
    ok = backend_->solve(problem_, &guess_, &solution_);
    if (!ok) *error = "solver: " + backend_->last_error();
  } catch (const std::exception& e) {
    *error = std::string("solver threw: ") + e.what();
  }
  const double elapsed = options_.time_model.enabled() ? options_.time_model.seconds(ok ? solution_.iterations : 0)
                                                      : now_s(options_.thread_cpu_clock) - t0;
  *solve_time_s = elapsed;
  solve_time_.update(elapsed);
  {
    std::lock_guard<std::mutex> lk(stats_mu_);
    ++stats_.solves;
    stats_.last_solve_time_s = elapsed;
    if (elapsed > stats_.max_solve_time_seen_s) stats_.max_solve_time_seen_s = elapsed;
    stats_.filtered_solve_time_s = solve_time_.value();
    if (!ok) {
      ++stats_.internal_errors;
    } else {
      const int st = static_cast<int>(solution_.status);
      if (st >= 0 && st < kNumSolveStatus) ++stats_.status_counts[st];
      ++stats_.ipopt_status_counts[ipopt_status_slot(solution_.ipopt_status)];
      if (solution_.ok()) ++stats_.successes; else ++stats_.failures;
    }
  }
  if (!ok) return 2;
  if (solution_.ok()) {
    previous_.valid = true;
    previous_.t_start = t_start;
    previous_.dt = problem_.dt;
    previous_.contact = problem_.contact;
    previous_.solution = solution_;
  }
  if (!make_plan(problem_, solution_, out)) {
    *error = "solution does not match the problem";
    std::lock_guard<std::mutex> lk(stats_mu_);
    ++stats_.internal_errors;
    return 2;
  }
  out->solve_time_s = elapsed;
  out->t_request = r.t;
  out->t_start = t_start;
  out->predicted_delay_s = delay;
  return 0;
}

bool RpcSolverThread::solve_blocking(const RpcRequest& r, RpcPlan* out) {
  if (!valid(r, static_cast<int>(ctx_.physics.hip_B.size()))) {
    sync_error_ = "invalid request: non-finite values, no gait or a leg count that does not match the robot";
    return false;
  }
  double t = 0.0;
  std::string err;
  const int rc = solve_one(r, out, &t, &err);
  if (rc != 0) {
    sync_error_ = err;
    return false;
  }
  out->id = 0;
  sync_error_.clear();
  return true;
}

const std::string& RpcSolverThread::last_error() const { return sync_error_; }

void RpcSolverThread::run() {
  RpcRequest req;
  std::string err;
  for (;;) {
    {
      std::unique_lock<std::mutex> lk(req_mu_);
      req_cv_.wait(lk, [this] { return stop_ || has_pending_; });
      if (stop_) return;
      req = pending_;
      has_pending_ = false;
    }
    RpcPlan& slot = (*slots_)[back_];
    double t = 0.0;
    if (solve_one(req, &slot, &t, &err) != 0) continue;
    if (!solve_usable(slot.status)) continue;  // counted; nothing usable to publish
    if (t > options_.max_solve_time_s) {
      std::lock_guard<std::mutex> lk(stats_mu_);
      ++stats_.timeouts;
      continue;
    }
    slot.id = next_id_++;
    {
      std::lock_guard<std::mutex> lk(pub_mu_);
      std::swap(back_, middle_);
      fresh_ = true;
    }
    std::lock_guard<std::mutex> lk(stats_mu_);
    ++stats_.published;
  }
}

RpcThreadStats RpcSolverThread::stats() const {
  RpcThreadStats s;
  {
    std::lock_guard<std::mutex> lk(stats_mu_);
    s = stats_;
  }
  s.requests_accepted = n_accepted_.load(std::memory_order_relaxed);
  s.requests_busy = n_busy_.load(std::memory_order_relaxed);
  s.requests_invalid = n_invalid_.load(std::memory_order_relaxed);
  s.requests_superseded = n_superseded_.load(std::memory_order_relaxed);
  return s;
}

}  // namespace cheetah::rpc
