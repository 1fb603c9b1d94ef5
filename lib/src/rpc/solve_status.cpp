#include "rpc/solve_status.h"

namespace cheetah::rpc {

const char* solve_status_name(SolveStatus s) {
  switch (s) {
    case SolveStatus::kSuccess: return "success";
    case SolveStatus::kAcceptable: return "acceptable";
    case SolveStatus::kMaxIterations: return "max_iterations";
    case SolveStatus::kTimeLimit: return "time_limit";
    case SolveStatus::kInfeasible: return "infeasible";
    case SolveStatus::kNumerical: return "numerical";
    case SolveStatus::kInvalidInput: return "invalid_input";
    case SolveStatus::kInternalError: return "internal_error";
    case SolveStatus::kNotSolved: return "not_solved";
  }
  return "unknown";
}

}  // namespace cheetah::rpc
