#include "rpc/rpc_plan.h"

namespace cheetah::rpc {

int RpcPlan::segment_at(double tau) const {
  if (!(tau >= 0.0)) return -1;
  double t = 0.0;
  for (int k = 0; k < num_segments; ++k) {
    t += dt[k];
    if (tau < t) return k;
  }
  return -1;
}

bool RpcPlan::state_at(double tau, StateVec* x_out) const {
  if (num_segments < 1) return false;
  if (!(tau > 0.0)) {
    *x_out = x[0];
    return true;
  }
  double t = 0.0;
  for (int k = 0; k < num_segments; ++k) {
    if (tau < t + dt[k] && dt[k] > 0.0) {
      const double a = (tau - t) / dt[k];
      *x_out = (1.0 - a) * x[k] + a * x[k + 1];
      return true;
    }
    t += dt[k];
  }
  *x_out = x[num_segments];
  return true;
}

bool make_plan(const RpcProblem& p, const RpcSolution& s, RpcPlan* out) {
  const int N = p.num_segments(), F = p.num_legs;
  if (N > kPlanMaxSegments || F > kPlanMaxLegs || N < 1 || F < 1) return false;
  if (static_cast<int>(s.x.size()) != N + 1 || static_cast<int>(s.r_W.size()) != N || static_cast<int>(s.f_W.size()) != N)
    return false;
  out->status = s.status;
  out->ipopt_status = s.ipopt_status;
  out->iterations = s.iterations;
  out->cost = s.cost;
  out->num_segments = N;
  out->num_legs = F;
  for (int k = 0; k <= N; ++k) out->x[k] = s.x[k];
  for (int k = 0; k < N; ++k) {
    if (static_cast<int>(s.r_W[k].size()) != F || static_cast<int>(s.f_W[k].size()) != F) return false;
    out->dt[k] = p.dt[k];
    for (int i = 0; i < F; ++i) {
      out->contact[k][i] = p.contact[k][i];
      out->r_W[k][i] = s.r_W[k][i];
      out->f_W[k][i] = s.f_W[k][i];
    }
  }
  return true;
}

}  // namespace cheetah::rpc
