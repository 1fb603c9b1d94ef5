// The library's own outcome of one RPC solve (the C API's cheetah_solve_status, same values), independent of
// the NLP solver.  IPOPT's ApplicationReturnStatus is kept beside it as a detail (ipopt_status); the one
// mapping from IPOPT's code is solve_status_from_ipopt (ipopt_adapter.cpp, the only file that includes IPOPT
// headers).  Every test of "can this plan be used" is solve_usable().
#pragma once

namespace cheetah::rpc {

enum class SolveStatus : int {
  kSuccess = 0,        // converged to the tolerance
  kAcceptable = 1,     // converged to the acceptable tolerance
  kMaxIterations = 2,  // iteration limit
  kTimeLimit = 3,      // the wall-clock budget (solver.max_cpu_time) ran out
  kInfeasible = 4,     // locally infeasible, or feasibility could not be restored
  kNumerical = 5,      // numerical trouble: step too small, diverging, step computation failed, NaN evaluated
  kInvalidInput = 6,   // the problem handed to the solver is malformed (too few degrees of freedom, bad bounds)
  kInternalError = 7,  // a solver option was refused, memory, an exception, or the adapter's own failure
  kNotSolved = 8,      // no solve has run (the default of a plan)
};
constexpr int kNumSolveStatus = 9;
// ipopt_status when no IPOPT run produced the outcome.
constexpr int kNoIpoptStatus = -1000;

// Success or acceptable: the solution may be used.
inline bool solve_usable(SolveStatus s) { return s == SolveStatus::kSuccess || s == SolveStatus::kAcceptable; }
// "success", "acceptable", "max_iterations", ...; "unknown" outside the enum.
const char* solve_status_name(SolveStatus s);
// IPOPT's ApplicationReturnStatus -> ours (ipopt_adapter.cpp).  Unknown codes are internal errors.
SolveStatus solve_status_from_ipopt(int ipopt_status);
// IPOPT's name of its code ("Solve_Succeeded", ...; "Unknown" otherwise), for messages and statistics.
const char* ipopt_status_name(int ipopt_status);

}  // namespace cheetah::rpc
