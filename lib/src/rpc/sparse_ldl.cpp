#include "rpc/sparse_ldl.h"

#include <suitesparse/camd.h>

#include <cmath>
#include <vector>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace cheetah::rpc::ldl {
namespace {

// y[rows[t]] -= v[t] * a for t in [0, len): the update of one column of L.  The rows of a column are distinct,
// so each entry takes exactly one update and the entries may be loaded and stored in pairs: every entry gets
// the same two operations (a product, rounded, then a difference, rounded) as the plain loop, so the result is
// the same bit for bit; SSE2's packed products and differences are IEEE per lane (no fused multiply-add).
inline void scatter_axpy(int len, const int* rows, const double* v, double a, double* y) {
  int t = 0;
#if defined(__SSE2__)
  const __m128d a2 = _mm_set1_pd(a);
  for (; t + 2 <= len; t += 2) {
    double* y0 = y + rows[t];
    double* y1 = y + rows[t + 1];
    const __m128d yy = _mm_loadh_pd(_mm_load_sd(y0), y1);
    const __m128d r = _mm_sub_pd(yy, _mm_mul_pd(_mm_loadu_pd(v + t), a2));
    _mm_storel_pd(y0, r);
    _mm_storeh_pd(y1, r);
  }
#endif
  for (; t < len; ++t) y[rows[t]] -= v[t] * a;
}

}  // namespace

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

int row_patterns(int n, const int* Ap, const int* Ai, const int* parent, int* Rp, int* Ri, int* work) {
  int* flag = work;
  int* stack = work + n;
  Rp[0] = 0;
  for (int k = 0; k < n; ++k) {
    // The columns met walking up the tree from each a_ik, i < k; each path is pushed in front of the earlier
    // ones, so that every column comes after the columns it depends on.
    int top = n;
    flag[k] = k;
    for (int p = Ap[k]; p < Ap[k + 1]; ++p) {
      int len = 0;
      for (int i = Ai[p]; flag[i] != k; i = parent[i]) {
        stack[len++] = i;
        flag[i] = k;
      }
      while (len > 0) stack[--top] = stack[--len];
    }
    int* row = Ri + Rp[k];
    for (int t = top; t < n; ++t) *row++ = stack[t];
    Rp[k + 1] = Rp[k] + (n - top);
  }
  return Rp[n];
}

int numeric(int n, const int* Ap, const int* Ai, const double* Ax, const double* diag, const double* scale,
            double zero_tol, const int* Lp, const int* Rp, const int* Ri, int* Li, double* Lx, double* D,
            double* y, int* fill) {
  int negative = 0;
  for (int k = 0; k < n; ++k) {
    // Scatter column k of the upper triangle (duplicates summed in order).
    y[k] = 0.0;
    fill[k] = 0;
    const int a_end = Ap[k + 1];
    for (int p = Ap[k]; p < a_end; ++p) y[Ai[p]] += Ax[p];
    // Sparse triangular solve for row k: l_ki = y_i / d_i, and the pivot d_k = a_kk - sum l_ki y_i.
    double d = diag[k];
    const int r_end = Rp[k + 1];
    for (int r = Rp[k]; r < r_end; ++r) {
      const int i = Ri[r];
      const double yi = y[i];
      y[i] = 0.0;
      const int begin = Lp[i];
      const int end = begin + fill[i];
      scatter_axpy(end - begin, Li + begin, Lx + begin, yi, y);
      const double lki = yi / D[i];
      d -= lki * yi;
      Li[end] = k;
      Lx[end] = lki;
      fill[i] = end - begin + 1;
    }
    if (!std::isfinite(d) || std::fabs(d) <= zero_tol * scale[k]) return -(k + 1);
    D[k] = d;
    if (d < 0.0) ++negative;
  }
  return negative;
}

void solve(int n, const int* Lp, const int* Li, const double* Lx, const double* D, double* x) {
  for (int j = 0; j < n; ++j) {
    const int begin = Lp[j];
    scatter_axpy(Lp[j + 1] - begin, Li + begin, Lx + begin, x[j], x);
  }
  for (int j = 0; j < n; ++j) x[j] /= D[j];
  // Backward: the dot product in its order (rows increasing), which is what makes the result repeatable.
  for (int j = n - 1; j >= 0; --j) {
    double s = x[j];
    const int end = Lp[j + 1];
    for (int p = Lp[j]; p < end; ++p) s -= Lx[p] * x[Li[p]];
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
