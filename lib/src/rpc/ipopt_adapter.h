// The only place that sees IPOPT: runs an RpcNlp through Ipopt::IpoptApplication and a TNLP that are both
// created once and reused (IPOPT itself still sizes its internal vectors on each OptimizeTNLP call).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "rpc/rpc_solver.h"

namespace cheetah::rpc {

class RpcNlp;

struct IpoptRunResult {
  SolveStatus status = SolveStatus::kNotSolved;  // solve_status_from_ipopt(ipopt_status)
  int ipopt_status = kNoIpoptStatus;              // Ipopt::ApplicationReturnStatus
  int iterations = 0;
  double cost = 0.0;
  bool derivative_error = false;  // the derivative checker printed a mismatch
};

// Calls into IPOPT's process-wide MA27 slot, which holds our dispatcher once a runner with linear_solver "ldl"
// exists (ipopt_adapter.cpp): numerical factorizations done by our LDL^T for our runners, MA27 calls of other
// IpoptApplications passed on to an HSL library, and those refused because there is none.
struct Ma27HookCounts {
  uint64_t ours = 0, forwarded = 0, refused = 0;
};
Ma27HookCounts ma27_hook_counts();

class IpoptRunner {
 public:
  explicit IpoptRunner(const RpcSolverOptions& options);
  ~IpoptRunner();
  // Solves from x_init.  same_structure: the NLP has exactly the sparsity of the previous run (then IPOPT's
  // algorithm objects and the symbolic factorization are kept).  With reuse_multipliers, the bound and
  // constraint multipliers of the previous run start IPOPT's warm start; primal_warm: x_init comes from a
  // previous solution (a smaller initial barrier parameter).  Returns false with a message on an internal
  // error.
  bool run(const RpcNlp& nlp, const double* x_init, bool same_structure, bool reuse_multipliers,
           bool primal_warm, IpoptRunResult* result, std::string* error);
  // Primal solution of the last run (size n).
  const std::vector<double>& x() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cheetah::rpc
