// Warm start of the next solve from the previous solution shifted in time, completed by the heuristics.
#pragma once

#include <cstdint>
#include <vector>

#include "rpc/rpc_problem.h"

namespace cheetah::rpc {

// The previous solve: its segment durations, contact schedule and solution.
struct PreviousSolve {
  bool valid = false;
  double t_start = 0.0;                       // controller time of its knot 0
  std::vector<double> dt;
  std::vector<std::vector<uint8_t>> contact;
  RpcSolution solution;
};

// Initial guess for `next` whose knot 0 is at controller time t_start: states at knot times covered by the
// previous horizon are interpolated from it; a leg's force and foot position in segment k are taken from the
// previous segment at the same time when that leg's contact mode agrees; everything else is the heuristic
// guess (the references).  Returns the number of segments that used the previous solution.
int shifted_warm_start(const PreviousSolve& prev, const RpcProblem& next, double t_start, RpcSolution* guess);

}  // namespace cheetah::rpc
