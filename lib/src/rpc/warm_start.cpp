#include "rpc/warm_start.h"

#include "rpc/problem_builder.h"

namespace cheetah::rpc {

int shifted_warm_start(const PreviousSolve& prev, const RpcProblem& next, double t_start, RpcSolution* g) {
  heuristic_guess(next, g);
  if (!prev.valid) return 0;
  const int Np = static_cast<int>(prev.dt.size());
  if (Np < 1 || static_cast<int>(prev.solution.x.size()) != Np + 1) return 0;
  std::vector<double> tp(Np + 1, 0.0);  // knot times of the previous solve, relative to its start
  for (int k = 0; k < Np; ++k) tp[k + 1] = tp[k] + prev.dt[k];
  const double shift = t_start - prev.t_start;
  const int N = next.num_segments();
  const int F = next.num_legs;
  auto state_at = [&](double s, StateVec* x) {
    if (s < 0.0 || s > tp[Np]) return false;
    int j = 0;
    while (j < Np - 1 && s > tp[j + 1]) ++j;
    const double w = prev.dt[j] > 0.0 ? (s - tp[j]) / prev.dt[j] : 0.0;
    *x = (1.0 - w) * prev.solution.x[j] + w * prev.solution.x[j + 1];
    return true;
  };
  double t = 0.0;
  int used = 0;
  for (int k = 0; k < N; ++k) {
    StateVec xk;
    if (state_at(t + next.dt[k] + shift, &xk)) g->x[k + 1] = xk;
    const double mid = t + 0.5 * next.dt[k] + shift;
    int j = -1;
    for (int q = 0; q < Np; ++q)
      if (mid >= tp[q] && mid < tp[q + 1]) j = q;
    bool any = false;
    if (j >= 0) {
      for (int i = 0; i < F && i < static_cast<int>(prev.contact[j].size()); ++i) {
        if (prev.contact[j][i] != next.contact[k][i]) continue;
        const Eigen::Vector3d p_foot = prev.solution.x[j].segment<3>(0) + prev.solution.r_W[j][i];
        g->r_W[k][i] = p_foot - g->x[k].segment<3>(0);
        g->f_W[k][i] = prev.solution.f_W[j][i];
        any = true;
      }
    }
    used += any;
    t += next.dt[k];
  }
  return used;
}

}  // namespace cheetah::rpc
