// What the solver thread needs from an NLP solver: one call that solves a problem from an initial guess.
// The IPOPT solver (rpc_solver.h) is wrapped by ipopt_backend.h; tests substitute their own.
#pragma once

#include <string>

#include "rpc/rpc_problem.h"

namespace cheetah::rpc {

class RpcSolverBackend {
 public:
  virtual ~RpcSolverBackend() = default;
  // Returns false only on an internal error (message in last_error()); the optimizer's outcome is
  // out->status (SolveStatus; the IPOPT backend's code in out->ipopt_status).
  virtual bool solve(const RpcProblem& problem, const RpcSolution* warm_start, RpcSolution* out) = 0;
  virtual const std::string& last_error() const = 0;
};

}  // namespace cheetah::rpc
