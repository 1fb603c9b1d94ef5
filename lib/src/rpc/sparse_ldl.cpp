#include "rpc/sparse_ldl.h"

#include <suitesparse/camd.h>

#include <cmath>
#include <vector>

namespace cheetah::rpc::ldl {

void symbolic(int n, const int* Ap, const int* Ai, int* parent, int* Lnz, int* work) {
  int* flag = work;
  for (int k = 0; k < n; ++k) {
    parent[k] = -1;
    flag[k] = k;
    Lnz[k] = 0;
    // Row k of L has a nonzero in every column met walking up the tree from each a_ik, i < k.
    for (int p = Ap[k]; p < Ap[k + 1]; ++p) {
      for (int i = Ai[p]; flag[i] != k; i = parent[i]) {
        if (parent[i] == -1) parent[i] = k;
        ++Lnz[i];
        flag[i] = k;
      }
    }
  }
}

int numeric(int n, const int* Ap, const int* Ai, const double* Ax, const double* diag, const double* scale,
            double zero_tol, const int* Lp, const int* parent, int* Li, double* Lx, double* D, double* y,
            int* pattern, int* flag, int* fill) {
  int negative = 0;
  for (int k = 0; k < n; ++k) {
    // Scatter column k of the upper triangle and find the pattern of row k of L in topological order.
    y[k] = 0.0;
    int top = n;
    flag[k] = k;
    fill[k] = 0;
    for (int p = Ap[k]; p < Ap[k + 1]; ++p) {
      int i = Ai[p];
      y[i] += Ax[p];
      int len = 0;
      for (; flag[i] != k; i = parent[i]) {
        pattern[len++] = i;
        flag[i] = k;
      }
      while (len > 0) pattern[--top] = pattern[--len];
    }
    // Sparse triangular solve for row k: l_ki = y_i / d_i, and the pivot d_k = a_kk - sum l_ki y_i.
    double d = diag[k];
    for (; top < n; ++top) {
      const int i = pattern[top];
      const double yi = y[i];
      y[i] = 0.0;
      const int end = Lp[i] + fill[i];
      for (int p = Lp[i]; p < end; ++p) y[Li[p]] -= Lx[p] * yi;
      const double lki = yi / D[i];
      d -= lki * yi;
      Li[end] = k;
      Lx[end] = lki;
      ++fill[i];
    }
    if (!std::isfinite(d) || std::fabs(d) <= zero_tol * scale[k]) return -(k + 1);
    D[k] = d;
    if (d < 0.0) ++negative;
  }
  return negative;
}

void solve(int n, const int* Lp, const int* Li, const double* Lx, const double* D, double* x) {
  for (int j = 0; j < n; ++j) {
    const double xj = x[j];
    for (int p = Lp[j]; p < Lp[j + 1]; ++p) x[Li[p]] -= Lx[p] * xj;
  }
  for (int j = 0; j < n; ++j) x[j] /= D[j];
  for (int j = n - 1; j >= 0; --j) {
    double s = x[j];
    for (int p = Lp[j]; p < Lp[j + 1]; ++p) s -= Lx[p] * x[Li[p]];
    x[j] = s;
  }
}

bool order_primal_first(int n, const int* Ap, const int* Ai, const int* delayed, int* perm, double* lnz) {
  std::vector<int> sets(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) sets[static_cast<size_t>(i)] = delayed[i] != 0 ? 1 : 0;
  double control[CAMD_CONTROL];
  double info[CAMD_INFO];
  camd_defaults(control);
  const int status = camd_order(n, Ap, Ai, perm, control, info, sets.data());
  if (status != CAMD_OK && status != CAMD_OK_BUT_JUMBLED) return false;
  if (lnz) *lnz = info[CAMD_LNZ];
  return true;
}

}  // namespace cheetah::rpc::ldl
