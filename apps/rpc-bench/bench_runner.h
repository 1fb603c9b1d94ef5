// Times the RPC NLP solver on instances: repeats each solve from the references (no warm start, the same
// initial point an independent formulation gets) and summarizes.
#pragma once

#include <string>
#include <vector>

#include "rpc/rpc_instance_json.h"
#include "rpc/rpc_solver.h"

namespace cheetah::rpc::bench {

struct BenchResult {
  std::string name;
  int num_segments = 0;
  int n = 0, m = 0, nnz_jacobian = 0, nnz_hessian = 0;
  SolveStatus status = SolveStatus::kNotSolved;
  int ipopt_status = kNoIpoptStatus;  // IPOPT ApplicationReturnStatus, the detail
  int iterations = 0;
  double cost = 0.0;
  double median_ms = 0.0, p99_ms = 0.0, min_ms = 0.0;  // wall time of solve()
  double cpu_median_ms = 0.0;                            // CPU time of the solving thread
  // Re-solve from the previous solution (warm start: primal and multipliers), as the solver thread does.
  int warm_iterations = 0;
  double warm_median_ms = 0.0;
  RpcSolution solution;
};

// Returns false with a message on an internal solver error.
bool run_bench(const RpcInstance& instance, int repeats, RpcNlpSolver* solver, BenchResult* out, std::string* error);
std::string results_to_json(const std::vector<BenchResult>& results);
std::string results_to_table(const std::vector<BenchResult>& results);

}  // namespace cheetah::rpc::bench
