// The RPC NLP solver: owns the NLP layout (rpc_nlp.h) and one IPOPT application and TNLP that are reused
// across solves.  One solver per thread; solve() is not re-entrant.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "rpc/rpc_problem.h"

namespace cheetah::rpc {

struct RpcSolverOptions {
  int max_iterations = 100;
  double max_cpu_time_s = 0.05;   // thesis: 50 ms maximum solve time
  double tol = 1e-6;
  int print_level = 0;
  bool derivative_check = false;  // IPOPT's own derivative checker
  bool warm_start = true;
  // IPOPT's KKT solver: "ldl" (kkt_ma27.h, the default) or "mumps".
  std::string linear_solver = "ldl";
};

class RpcNlp;
class IpoptRunner;

class RpcNlpSolver {
 public:
  RpcNlpSolver(int num_legs, int max_segments, const RpcSolverOptions& options);
  ~RpcNlpSolver();
  RpcNlpSolver(const RpcNlpSolver&) = delete;
  RpcNlpSolver& operator=(const RpcNlpSolver&) = delete;

  // warm_start may be nullptr (then the problem's references are the initial guess).  Returns false only on
  // an internal error (message in last_error()); the outcome is out->status (SolveStatus;
  // IPOPT's own code in out->ipopt_status).
  // With options.warm_start, a warm_start with the same number of segments gives the primal initial point;
  // IPOPT's multipliers are reused as well when the previous solve had the same contact schedule.
  bool solve(const RpcProblem& problem, const RpcSolution* warm_start, RpcSolution* out);
  const std::string& last_error() const { return last_error_; }

  // Sizes of the last configured problem (for tests and benchmarks).
  int num_variables() const;
  int num_constraints() const;
  int nnz_jacobian() const;
  int nnz_hessian() const;
  // IPOPT's derivative checker found no error in the last solve (only meaningful with derivative_check).
  bool derivative_check_passed() const { return derivative_check_passed_; }

 private:
  int num_legs_;
  int max_segments_;
  RpcSolverOptions options_;
  std::unique_ptr<RpcNlp> nlp_;
  std::unique_ptr<IpoptRunner> runner_;
  std::vector<double> x_init_;
  std::vector<uint8_t> last_contact_;  // flattened schedule of the previous solve, for multiplier reuse
  int last_N_ = -1;
  bool derivative_check_passed_ = false;
  std::string last_error_;
};

}  // namespace cheetah::rpc
