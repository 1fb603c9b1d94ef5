#include "rpc/rpc_solver.h"

#include <chrono>

#include "rpc/ipopt_adapter.h"
#include "rpc/rpc_nlp.h"

namespace cheetah::rpc {

RpcNlpSolver::RpcNlpSolver(int num_legs, int max_segments, const RpcSolverOptions& options)
    : num_legs_(num_legs),
      max_segments_(max_segments),
      options_(options),
      nlp_(new RpcNlp(num_legs, max_segments)),
      runner_(new IpoptRunner(options)) {
  x_init_.reserve(static_cast<size_t>(max_segments * (12 + 6 * num_legs) + 12));
  last_contact_.reserve(static_cast<size_t>(max_segments * num_legs));
}

RpcNlpSolver::~RpcNlpSolver() = default;

int RpcNlpSolver::num_variables() const { return nlp_->n(); }
int RpcNlpSolver::num_constraints() const { return nlp_->m(); }
int RpcNlpSolver::nnz_jacobian() const { return nlp_->nnz_jacobian(); }
int RpcNlpSolver::nnz_hessian() const { return nlp_->nnz_hessian(); }

bool RpcNlpSolver::solve(const RpcProblem& problem, const RpcSolution* warm_start, RpcSolution* out) {
  const auto t0 = std::chrono::steady_clock::now();
  if (out == nullptr) {
    last_error_ = "solve: out is null";
    return false;
  }
  if (num_legs_ < 1 || max_segments_ < 1) {
    last_error_ = "solver constructed with num_legs < 1 or max_segments < 1";
    return false;
  }
  if (!nlp_->configure(problem, &last_error_)) return false;
  const int N = problem.num_segments();
  x_init_.resize(static_cast<size_t>(nlp_->n()));
  bool primal_from_warm = false;
  if (options_.warm_start && warm_start != nullptr) primal_from_warm = nlp_->pack(*warm_start, x_init_.data());
  if (!primal_from_warm) nlp_->reference_point(x_init_.data());

  // Multipliers are only meaningful for the very same row layout: same N and contact schedule.
  bool same_schedule = N == last_N_;
  if (same_schedule)
    for (int k = 0; k < N && same_schedule; ++k)
      for (int i = 0; i < num_legs_; ++i)
        if (last_contact_[k * num_legs_ + i] != problem.contact[k][i] ||
            last_contact_[N * num_legs_ + i] != problem.foot_planted[i]) {
          same_schedule = false;
          break;
        }
  last_N_ = N;
  last_contact_.resize(static_cast<size_t>((N + 1) * num_legs_));
  for (int k = 0; k < N; ++k)
    for (int i = 0; i < num_legs_; ++i) last_contact_[k * num_legs_ + i] = problem.contact[k][i];
  for (int i = 0; i < num_legs_; ++i) last_contact_[N * num_legs_ + i] = problem.foot_planted[i];

  IpoptRunResult res;
  if (!runner_->run(*nlp_, x_init_.data(), same_schedule, primal_from_warm && same_schedule, primal_from_warm, &res,
                    &last_error_))
    return false;
  derivative_check_passed_ = options_.derivative_check && !res.derivative_error;
  nlp_->unpack(runner_->x().data(), out);
  out->status = res.status;
  out->ipopt_status = res.ipopt_status;
  out->iterations = res.iterations;
  out->cost = nlp_->objective(runner_->x().data());
  out->solve_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return true;
}

}  // namespace cheetah::rpc
