// C API shim of the RPC (lib/include/cheetahrpc/rpc.h).
#include <cstring>
#include <fstream>
#include <memory>
#include <string>

#include "capi/capi_util.h"
#include "capi/capi_convert.h"
#include "cheetahrpc/rpc.h"
#include "gait/gait_table.h"
#include "rpc/ipopt_backend.h"
#include "rpc/rpc_instance_json.h"
#include "rpc/rpc_solver.h"
#include "rpc/solver_thread.h"

static_assert(CHEETAH_RPC_MAX_SEGMENTS == cheetah::rpc::kPlanMaxSegments, "plan capacity");
static_assert(CHEETAH_NUM_LEGS_MAX == cheetah::rpc::kPlanMaxLegs, "leg capacity");
static_assert(CHEETAH_RPC_MAX_STATUS >= cheetah::rpc::kNumStatusSlots, "status slots");
static_assert(CHEETAH_SOLVE_STATUS_COUNT == cheetah::rpc::kNumSolveStatus, "solve status count");
static_assert(CHEETAH_SOLVE_SUCCESS == static_cast<int>(cheetah::rpc::SolveStatus::kSuccess) &&
                  CHEETAH_SOLVE_ACCEPTABLE == static_cast<int>(cheetah::rpc::SolveStatus::kAcceptable) &&
                  CHEETAH_SOLVE_MAX_ITERATIONS == static_cast<int>(cheetah::rpc::SolveStatus::kMaxIterations) &&
                  CHEETAH_SOLVE_TIME_LIMIT == static_cast<int>(cheetah::rpc::SolveStatus::kTimeLimit) &&
                  CHEETAH_SOLVE_INFEASIBLE == static_cast<int>(cheetah::rpc::SolveStatus::kInfeasible) &&
                  CHEETAH_SOLVE_NUMERICAL == static_cast<int>(cheetah::rpc::SolveStatus::kNumerical) &&
                  CHEETAH_SOLVE_INVALID_INPUT == static_cast<int>(cheetah::rpc::SolveStatus::kInvalidInput) &&
                  CHEETAH_SOLVE_INTERNAL_ERROR == static_cast<int>(cheetah::rpc::SolveStatus::kInternalError) &&
                  CHEETAH_SOLVE_NOT_SOLVED == static_cast<int>(cheetah::rpc::SolveStatus::kNotSolved),
              "the C enum is the library's SolveStatus");
static_assert(CHEETAH_NO_IPOPT_STATUS == cheetah::rpc::kNoIpoptStatus, "no-IPOPT marker");

struct cheetah_rpc : cheetah::capi::HandleBase {
  std::unique_ptr<cheetah::rpc::RpcSolverThread> thread;
  int num_legs = 0;
  bool async = false;
  cheetah::rpc::RpcPlan sync_plan;
};

namespace {

using cheetah::capi::guarded;
using cheetah::capi::require;
using cheetah::capi::require_finite;
using cheetah::capi::require_not_null;
namespace rpc = cheetah::rpc;

void copy_message(const std::string& msg, char* err, size_t errlen) {
  if (!err || errlen == 0) return;
  const size_t n = msg.size() < errlen - 1 ? msg.size() : errlen - 1;
  std::memcpy(err, msg.data(), n);
  err[n] = '\0';
}

void require_file(const char* path, const char* what) {
  require_not_null(path, what);
  std::ifstream f(path);
  require(f.good(), CHEETAH_ERR_FILE, std::string(what) + ": cannot open '" + path + "'");
}

// Input -> request; checks everything (no allocation on success).
void to_request(const cheetah_rpc* h, const cheetah_rpc_input* in, rpc::RpcRequest* r) {
  require_not_null(in, "input");
  const auto& gaits = cheetah::standard_gaits();
  require(in->gait >= 0 && in->gait < static_cast<int>(gaits.size()), CHEETAH_ERR_INVALID_ARGUMENT,
          "input.gait out of range");
  require(in->num_legs == h->num_legs, CHEETAH_ERR_INVALID_ARGUMENT, "input.num_legs does not match the robot");
  require_finite(&in->t, 1, "input.t");
  require_finite(in->p_W, 3, "input.p_W");
  require_finite(in->rpy, 3, "input.rpy");
  require_finite(in->v_W, 3, "input.v_W");
  require_finite(in->rpy_rate, 3, "input.rpy_rate");
  require_finite(in->leg_phase, in->num_legs, "input.leg_phase");
  for (int i = 0; i < in->num_legs; ++i)
    require(in->leg_phase[i] >= 0.0 && in->leg_phase[i] < 1.0, CHEETAH_ERR_INVALID_ARGUMENT,
            "input.leg_phase[" + std::to_string(i) + "] must be in [0, 1)");
  require_finite(&in->p_foot_W[0][0], 3 * in->num_legs, "input.p_foot_W");
  require_finite(&in->f_applied_W[0][0], 3 * in->num_legs, "input.f_applied_W");
  require_finite(in->v_des_B, 3, "input.v_des_B");
  require_finite(&in->yaw_rate_des, 1, "input.yaw_rate_des");
  require_finite(&in->height_des, 1, "input.height_des");
  require_finite(&in->ground_z, 1, "input.ground_z");
  require(in->height_des > 0.0, CHEETAH_ERR_INVALID_ARGUMENT, "input.height_des must be > 0");
  r->t = in->t;
  for (int j = 0; j < 3; ++j) {
    r->x_hat[j] = in->p_W[j];
    r->x_hat[3 + j] = in->rpy[j];
    r->x_hat[6 + j] = in->v_W[j];
    r->x_hat[9 + j] = in->rpy_rate[j];
  }
  r->gait = gaits[static_cast<std::size_t>(in->gait)];
  r->num_legs = in->num_legs;
  for (int i = 0; i < in->num_legs; ++i) {
    r->leg_phase[i] = in->leg_phase[i];
    r->p_foot_W[i] = Eigen::Vector3d(in->p_foot_W[i][0], in->p_foot_W[i][1], in->p_foot_W[i][2]);
    r->f_applied_W[i] = Eigen::Vector3d(in->f_applied_W[i][0], in->f_applied_W[i][1], in->f_applied_W[i][2]);
    r->foot_in_contact[i] = in->foot_in_contact[i] ? 1 : 0;
  }
  r->command.v_des_B = Eigen::Vector3d(in->v_des_B[0], in->v_des_B[1], in->v_des_B[2]);
  r->command.yaw_rate_des = in->yaw_rate_des;
  r->command.height_des = in->height_des;
  r->ground_z = in->ground_z;
}

void from_plan(const rpc::RpcPlan& p, cheetah_rpc_plan* out) {
  std::memset(out, 0, sizeof(*out));
  out->id = p.id;
  out->status = static_cast<int>(p.status);
  out->ipopt_status = p.ipopt_status;
  out->iterations = p.iterations;
  out->cost = p.cost;
  out->solve_time_s = p.solve_time_s;
  out->t_request = p.t_request;
  out->t_start = p.t_start;
  out->predicted_delay_s = p.predicted_delay_s;
  out->num_segments = p.num_segments;
  out->num_legs = p.num_legs;
  for (int k = 0; k <= p.num_segments; ++k)
    for (int j = 0; j < 12; ++j) out->x[k][j] = p.x[k][j];
  for (int k = 0; k < p.num_segments; ++k) {
    out->dt[k] = p.dt[k];
    for (int i = 0; i < p.num_legs; ++i) {
      out->contact[k][i] = p.contact[k][i];
      for (int j = 0; j < 3; ++j) {
        out->r_W[k][i][j] = p.r_W[k][i][j];
        out->f_W[k][i][j] = p.f_W[k][i][j];
      }
    }
  }
}

template <class Body>
cheetah_status on_handle(cheetah_rpc* h, Body&& body) noexcept {
  if (!h) return CHEETAH_ERR_NULL_ARGUMENT;
  return guarded(h, std::forward<Body>(body));
}

}  // namespace

namespace cheetah::capi {
void plan_to_c(const rpc::RpcPlan& p, cheetah_rpc_plan* out) { from_plan(p, out); }
}  // namespace cheetah::capi

extern "C" {

cheetah_status cheetah_rpc_options_default(cheetah_rpc_options* out) {
  if (!out) return CHEETAH_ERR_NULL_ARGUMENT;
  out->robot_file = cheetah::capi::default_robot_file();
  out->rpc_file = cheetah::capi::default_rpc_file();
  out->heuristics_file = cheetah::capi::default_heuristics_file();
  out->async = 1;
  out->delay_compensation = 1;
  out->print_level = 0;
  out->heuristics = nullptr;
  return CHEETAH_OK;
}

cheetah_status cheetah_rpc_input_default(cheetah_rpc_input* out) {
  if (!out) return CHEETAH_ERR_NULL_ARGUMENT;
  std::memset(out, 0, sizeof(*out));
  out->height_des = 0.29;
  out->p_W[2] = 0.29;
  out->gait = 0;  // stand
  out->num_legs = 4;
  for (int i = 0; i < CHEETAH_NUM_LEGS_MAX; ++i) {
    out->leg_phase[i] = 0.5;
    out->foot_in_contact[i] = 1;
  }
  return CHEETAH_OK;
}

cheetah_status cheetah_rpc_create_ex(const cheetah_rpc_options* options, cheetah_rpc** out, char* err, size_t errlen) {
  if (!out) {
    copy_message("out is NULL", err, errlen);
    return CHEETAH_ERR_NULL_ARGUMENT;
  }
  *out = nullptr;
  cheetah::capi::HandleBase scratch;
  std::unique_ptr<cheetah_rpc> h;
  const cheetah_status s = guarded(&scratch, [&] {
    cheetah_rpc_options o;
    cheetah_rpc_options_default(&o);
    if (options) o = *options;
    require_file(o.robot_file, "robot_file");
    require_file(o.rpc_file, "rpc_file");
    require_file(o.heuristics_file, "heuristics_file");
    const cheetah::RobotModel robot = cheetah::load_robot_model(o.robot_file);
    const rpc::RpcConfig config = rpc::load_rpc_config(o.rpc_file);
    cheetah::HeuristicParams heur = cheetah::load_heuristic_params(o.heuristics_file);
    cheetah::capi::apply_heuristics_option(o.heuristics, &heur);
    require(robot.num_legs() >= 1 && robot.num_legs() <= CHEETAH_NUM_LEGS_MAX, CHEETAH_ERR_INVALID_ARGUMENT,
            "robot has an unsupported number of legs");
    h = std::make_unique<cheetah_rpc>();
    h->num_legs = robot.num_legs();
    h->async = o.async != 0;
    rpc::RpcThreadOptions to = rpc::thread_options_from_config(config);
    to.delay_compensation = o.delay_compensation != 0;
    to.start_thread = h->async;
    h->thread = std::make_unique<rpc::RpcSolverThread>(rpc::make_builder_context(robot, config, heur),
                                                       rpc::make_ipopt_backend(robot.num_legs(), config, o.print_level), to);
    return CHEETAH_OK;
  });
  copy_message(s == CHEETAH_OK ? std::string() : scratch.last_error, err, errlen);
  if (s == CHEETAH_OK) *out = h.release();
  return s;
}

cheetah_status cheetah_rpc_create(const cheetah_rpc_options* options, cheetah_rpc** out) {
  return cheetah_rpc_create_ex(options, out, nullptr, 0);
}

void cheetah_rpc_destroy(cheetah_rpc* rpc) { delete rpc; }

const char* cheetah_rpc_last_error(const cheetah_rpc* rpc) {
  return rpc ? rpc->last_error.c_str() : "NULL cheetah_rpc handle";
}

cheetah_status cheetah_rpc_gait_index(const char* name, int* out_index) {
  if (!name || !out_index) return CHEETAH_ERR_NULL_ARGUMENT;
  const auto& g = cheetah::standard_gaits();
  for (std::size_t i = 0; i < g.size(); ++i)
    if (std::strcmp(g[i].name(), name) == 0) {
      *out_index = static_cast<int>(i);
      return CHEETAH_OK;
    }
  return CHEETAH_ERR_INVALID_ARGUMENT;
}

const char* cheetah_solve_status_name(int status) {
  if (status < 0 || status >= CHEETAH_SOLVE_STATUS_COUNT) return "unknown";
  return rpc::solve_status_name(static_cast<rpc::SolveStatus>(status));
}

int cheetah_solve_status_usable(int status) {
  return status >= 0 && status < CHEETAH_SOLVE_STATUS_COUNT && rpc::solve_usable(static_cast<rpc::SolveStatus>(status))
             ? 1 : 0;
}

cheetah_status cheetah_rpc_solve(cheetah_rpc* h, const cheetah_rpc_input* input, cheetah_rpc_plan* out) {
  return on_handle(h, [&] {
    require_not_null(out, "out");
    rpc::RpcRequest r;
    to_request(h, input, &r);
    if (!h->thread->solve_blocking(r, &h->sync_plan)) throw cheetah::capi::StatusError(CHEETAH_ERR_INTERNAL, h->thread->last_error());
    from_plan(h->sync_plan, out);
    if (!rpc::solve_usable(h->sync_plan.status))
      throw cheetah::capi::StatusError(CHEETAH_ERR_SOLVER,
                                       std::string("solve status ") + rpc::solve_status_name(h->sync_plan.status) +
                                           " (IPOPT " + std::to_string(out->ipopt_status) + " " +
                                           rpc::ipopt_status_name(out->ipopt_status) + ")");
    return CHEETAH_OK;
  });
}

cheetah_status cheetah_rpc_request(cheetah_rpc* h, const cheetah_rpc_input* input) {
  return on_handle(h, [&] {
    require(h->async, CHEETAH_ERR_NOT_READY, "handle was created without the solver thread (async = 0)");
    rpc::RpcRequest r;
    to_request(h, input, &r);
    switch (h->thread->request(r)) {
      case rpc::RequestResult::kAccepted: return CHEETAH_OK;
      case rpc::RequestResult::kBusy: return CHEETAH_ERR_BUSY;
      case rpc::RequestResult::kInvalid: throw cheetah::capi::StatusError(CHEETAH_ERR_INVALID_ARGUMENT, "request refused");
      case rpc::RequestResult::kStopped: break;
    }
    throw cheetah::capi::StatusError(CHEETAH_ERR_NOT_READY, "solver thread stopped");
  });
}

cheetah_status cheetah_rpc_poll(cheetah_rpc* h, cheetah_rpc_plan* out, int* out_is_new) {
  return on_handle(h, [&] {
    require_not_null(out, "out");
    bool is_new = false;
    const rpc::RpcPlan* p = h->thread->poll(&is_new);
    if (out_is_new) *out_is_new = is_new ? 1 : 0;
    if (!p) return CHEETAH_ERR_NOT_READY;
    from_plan(*p, out);
    return CHEETAH_OK;
  });
}

cheetah_status cheetah_rpc_statistics(cheetah_rpc* h, cheetah_rpc_stats* out) {
  return on_handle(h, [&] {
    require_not_null(out, "out");
    const rpc::RpcThreadStats s = h->thread->stats();
    std::memset(out, 0, sizeof(*out));
    out->requests_accepted = s.requests_accepted;
    out->requests_busy = s.requests_busy;
    out->requests_invalid = s.requests_invalid;
    out->requests_superseded = s.requests_superseded;
    out->solves = s.solves;
    out->successes = s.successes;
    out->failures = s.failures;
    out->internal_errors = s.internal_errors;
    out->build_errors = s.build_errors;
    out->timeouts = s.timeouts;
    out->published = s.published;
    out->last_solve_time_s = s.last_solve_time_s;
    out->max_solve_time_s = s.max_solve_time_seen_s;
    out->filtered_solve_time_s = s.filtered_solve_time_s;
    for (int i = 0; i < rpc::kNumSolveStatus; ++i) out->status_count[i] = s.status_counts[i];
    out->num_ipopt_status = rpc::kNumStatusSlots;
    for (int i = 0; i < rpc::kNumStatusSlots; ++i) {
      out->ipopt_status_code[i] =
          i < static_cast<int>(rpc::kIpoptStatusCodes.size()) ? rpc::kIpoptStatusCodes[i] : CHEETAH_NO_IPOPT_STATUS;
      out->ipopt_status_count[i] = s.ipopt_status_counts[i];
    }
    return CHEETAH_OK;
  });
}

// The same solve as rpc-bench's (apps/rpc-bench/main.cpp, bench_runner.cpp): default NLP options without the
// real-time limit, a solver sized for this instance, no warm start.
cheetah_status cheetah_rpc_solve_instance_file(const char* path, cheetah_rpc_plan* out, char* err, size_t errlen) {
  return cheetah::capi::create_guarded(err, errlen, [&] {
    require_not_null(path, "path");
    require_not_null(out, "out");
    std::string text, error;
    // (the message is built after the call: argument evaluation order is unspecified)
    if (!rpc::read_text_file(path, &text, &error)) throw cheetah::capi::StatusError(CHEETAH_ERR_FILE, error);
    rpc::RpcInstance inst;
    if (!rpc::instance_from_json(text, &inst, &error))
      throw cheetah::capi::StatusError(CHEETAH_ERR_PARSE, std::string(path) + ": " + error);
    const int N = inst.problem.num_segments(), F = inst.problem.num_legs;
    require(N >= 1 && N <= CHEETAH_RPC_MAX_SEGMENTS && F >= 1 && F <= CHEETAH_NUM_LEGS_MAX,
            CHEETAH_ERR_INVALID_ARGUMENT, std::string(path) + ": the instance does not fit a cheetah_rpc_plan");
    rpc::RpcSolverOptions options;
    options.max_cpu_time_s = 1e4;  // as rpc-bench: a measurement, not the real-time budget
    rpc::RpcNlpSolver solver(F, N, options);
    rpc::RpcSolution sol;
    if (!solver.solve(inst.problem, nullptr, &sol))
      throw cheetah::capi::StatusError(CHEETAH_ERR_INTERNAL, std::string(path) + ": " + solver.last_error());
    auto plan = std::make_unique<rpc::RpcPlan>();
    require(rpc::make_plan(inst.problem, sol, plan.get()), CHEETAH_ERR_INTERNAL, "solution does not match the instance");
    plan->solve_time_s = sol.solve_time_s;
    from_plan(*plan, out);
    require(sol.ok(), CHEETAH_ERR_SOLVER,
            std::string(path) + ": solve status " + rpc::solve_status_name(sol.status) + " (IPOPT " +
                std::to_string(sol.ipopt_status) + " " + rpc::ipopt_status_name(sol.ipopt_status) + ")");
    return CHEETAH_OK;
  });
}

}  // extern "C"
