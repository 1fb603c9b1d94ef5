#include "rpc/kkt_ma27.h"


#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "rpc/sparse_ldl.h"

namespace cheetah::rpc {
namespace {

// IW layout after a factorization: a header, then perm (N), Lp (N + 1), Li (nnz(L)).  A: the caller's values
// (NZ), then Lx (nnz(L)), then D (N).  IKEEP: perm (N), the delayed flags (N), then the order's state.
constexpr int kMagic = 0x4c444c54;
constexpr int kHeader = 4;  // magic, N, nnz(L), offset of Lx in A
constexpr int kOrdered = 0x4f524452;
// OrderEntry::slot of a triplet on the diagonal, and of one out of range (skipped, as MA27 does).
constexpr int kDiagonal = -1;
constexpr int kOutOfRange = -2;
// A pivot smaller than this times the largest entry of its row is zero (the matrix is singular).
constexpr double kZeroPivot = 1e-14;

// The orders and elimination trees of the last patterns factorized on this thread.  IPOPT 3.11 re-runs the
// analysis (MA27AD) at every solve, even when the KKT pattern is one it has factorized before; the cache
// spares CAMD and the tree then.  A trotting robot's contact schedules cycle through a few layouts (one per
// gait phase the horizon starts in), so the cache holds several, the least recently used replaced.  Keyed by
// the pattern's hash and size and the zero-diagonal rows.
struct OrderEntry {
  int n = -1, nz = -1;
  unsigned long long hash = 0;
  std::vector<int> delayed, perm, parent, lnz, rp, ri;  // order, elimination tree, column counts, row patterns
  // The permuted upper triangle's structure (Ap, Ai) and where each of IPOPT's triplets goes: its permuted row
  // and column, and its slot in Ax (or kDiagonal, or kOutOfRange).  Empty until the first assembly in this order.
  std::vector<int> Ap, Ai, slot, prow, pcol;
  long long nnz_l = -1;
  unsigned long long used = 0;  // last use, for replacement
};
constexpr int kOrderCacheSize = 16;

struct OrderCache {
  OrderEntry entries[kOrderCacheSize];
  unsigned long long clock = 0;
  long long largest_nnz_l = -1;  // of any factorization on this thread: a first estimate for a new pattern
  // The entry for this pattern (and these zero-diagonal rows, when given), or nullptr.
  OrderEntry* find(int n, int nz, unsigned long long h, const int* delayed) {
    for (OrderEntry& e : entries)
      if (e.n == n && e.nz == nz && e.hash == h &&
          (delayed == nullptr || std::equal(delayed, delayed + n, e.delayed.begin()))) {
        e.used = ++clock;
        return &e;
      }
    return nullptr;
  }
  OrderEntry& replace() {
    OrderEntry* oldest = &entries[0];
    for (OrderEntry& e : entries)
      if (e.used < oldest->used) oldest = &e;
    oldest->used = ++clock;
    return *oldest;
  }
};

struct Scratch {
  std::vector<int> colp, rowi, delayed, pinv, parent, lnz, rp, ri, flag, fill, Ap, Ai;
  std::vector<double> Ax, diag, scale, y;
  OrderCache cache;
};
Scratch& scratch() {
  thread_local Scratch s;
  return s;
}

unsigned long long pattern_hash(int n, int nz, const int* irn, const int* icn) {
  unsigned long long h = 1469598103934665603ULL ^ static_cast<unsigned long long>(n);
  for (int t = 0; t < nz; ++t) {
    h = (h ^ static_cast<unsigned int>(irn[t])) * 1099511628211ULL;
    h = (h ^ static_cast<unsigned int>(icn[t])) * 1099511628211ULL;
  }
  return h;
}

int count_out_of_range(int n, int nz, const int* irn, const int* icn) {
  int bad = 0;
  for (int t = 0; t < nz; ++t)
    if (irn[t] < 1 || irn[t] > n || icn[t] < 1 || icn[t] > n) ++bad;
  return bad;
}

bool in_range(int n, int r, int c) { return r >= 0 && r < n && c >= 0 && c < n; }

// The off-diagonal pattern by columns (one triangle), for CAMD.
void pattern_by_columns(int n, int nz, const int* irn, const int* icn, Scratch& s) {
  s.colp.assign(static_cast<size_t>(n) + 1, 0);
  for (int t = 0; t < nz; ++t) {
    const int r = irn[t] - 1, c = icn[t] - 1;
    if (in_range(n, r, c) && r != c) ++s.colp[static_cast<size_t>(c) + 1];
  }
  for (int j = 0; j < n; ++j) s.colp[static_cast<size_t>(j) + 1] += s.colp[static_cast<size_t>(j)];
  s.rowi.resize(static_cast<size_t>(std::max(1, s.colp[static_cast<size_t>(n)])));
  s.fill.assign(s.colp.begin(), s.colp.end() - 1);
  for (int t = 0; t < nz; ++t) {
    const int r = irn[t] - 1, c = icn[t] - 1;
    if (in_range(n, r, c) && r != c) s.rowi[static_cast<size_t>(s.fill[static_cast<size_t>(c)]++)] = r;
  }
}

}  // namespace

extern "C" {

void cheetah_ldl_ma27id(int* icntl, double* cntl) {
  std::fill(icntl, icntl + 30, 0);
  icntl[0] = 6;  // error and diagnostic streams, as MA27 (nothing is printed here)
  icntl[1] = 6;
  std::fill(cntl, cntl + 5, 0.0);
  cntl[0] = 0.1;
}

void cheetah_ldl_ma27ad(int* n, int* nz, const int* irn, const int* icn, int* /*iw*/, int* /*liw*/, int* ikeep,
                        int* /*iw1*/, int* nsteps, int* /*iflag*/, int* /*icntl*/, double* /*cntl*/, int* info,
                        double* ops) {
  std::fill(info, info + 20, 0);
  const int N = *n, NZ = *nz;
  if (N < 1) {
    info[0] = -1;
    info[1] = N;
    return;
  }
  if (NZ < 0) {
    info[0] = -2;
    info[1] = NZ;
    return;
  }
  Scratch& s = scratch();
  // The order is chosen at the first factorization, from the values; here only the memory is estimated: by
  // an earlier factorization of this pattern, by the largest one of this thread, or (the first time) by the
  // plain minimum-degree fill, twice over for the constrained order.
  double lnz = 0.0;
  const OrderEntry* known = s.cache.find(N, NZ, pattern_hash(N, NZ, irn, icn), nullptr);
  if (known != nullptr && known->nnz_l >= 0) {
    lnz = 0.5 * static_cast<double>(known->nnz_l);
  } else if (s.cache.largest_nnz_l >= 0) {
    // A new pattern of the same problem: half again the largest factor seen (too little only costs IPOPT
    // one more call with the size INFO(2) asks for).
    lnz = 0.75 * static_cast<double>(s.cache.largest_nnz_l);
  } else {
    pattern_by_columns(N, NZ, irn, icn, s);
    s.delayed.assign(static_cast<size_t>(N), 0);
    if (!ldl::order_primal_first(N, s.colp.data(), s.rowi.data(), s.delayed.data(), ikeep, &lnz)) {
      info[0] = -5;  // not an MA27 code: the ordering failed (out of memory)
      return;
    }
  }
  ikeep[2 * N] = 0;
  const double l = 2.0 * lnz + N;
  const double la = NZ + l + N + 1.0;
  const double liw = kHeader + 2.0 * N + 1.0 + l;
  const double cap = static_cast<double>(std::numeric_limits<int>::max() / 8);
  info[4] = static_cast<int>(std::min(la, cap));
  info[5] = static_cast<int>(std::min(liw, cap));
  *nsteps = 1;
  *ops = lnz;
  const int bad = count_out_of_range(N, NZ, irn, icn);
  if (bad > 0) {
    info[0] = 1;
    info[1] = bad;
  }
}

void cheetah_ldl_ma27bd(int* n, int* nz, const int* irn, const int* icn, double* a, int* la, int* iw, int* liw,
                        int* ikeep, int* /*nsteps*/, int* maxfrt, int* /*iw1*/, int* /*icntl*/, double* /*cntl*/,
                        int* info) {
  std::fill(info, info + 20, 0);
  const int N = *n, NZ = *nz;
  if (N < 1 || NZ < 0) {
    info[0] = N < 1 ? -1 : -2;
    info[1] = N < 1 ? N : NZ;
    return;
  }
  iw[0] = 0;  // no factorization until this one completes
  Scratch& s = scratch();
  const unsigned long long h = pattern_hash(N, NZ, irn, icn);
  const size_t nn = static_cast<size_t>(N);
  int* perm = ikeep;
  if (ikeep[2 * N] != kOrdered) {
    // First factorization since the analysis: rows whose diagonal is zero (constraints) are eliminated last.
    s.diag.assign(nn, 0.0);
    for (int t = 0; t < NZ; ++t) {
      const int r = irn[t] - 1, c = icn[t] - 1;
      if (in_range(N, r, c) && r == c) s.diag[static_cast<size_t>(r)] += a[t];
    }
    int* delayed = ikeep + N;
    for (int i = 0; i < N; ++i) delayed[i] = s.diag[static_cast<size_t>(i)] == 0.0 ? 1 : 0;
    if (const OrderEntry* e = s.cache.find(N, NZ, h, delayed)) {
      std::copy(e->perm.begin(), e->perm.end(), perm);
    } else {
      pattern_by_columns(N, NZ, irn, icn, s);
      if (!ldl::order_primal_first(N, s.colp.data(), s.rowi.data(), delayed, perm, nullptr)) {
        info[0] = -5;
        return;
      }
      OrderEntry& c = s.cache.replace();
      c.n = N;
      c.nz = NZ;
      c.hash = h;
      c.delayed.assign(delayed, delayed + N);
      c.perm.assign(perm, perm + N);
      c.nnz_l = -1;  // the tree is computed below
      c.slot.clear();  // and the assembly recorded
      c.Ap.clear();
    }
    ikeep[2 * N] = kOrdered;
  }
  // The permuted upper triangle by columns, the diagonal, and the size of each row.  Its structure depends on
  // the pattern and the order only: the first time in a cached order it is built from the triplets and kept
  // with each triplet's destination, later only the values are placed (the same additions, in triplet order).
  OrderEntry* c = s.cache.find(N, NZ, h, ikeep + N);
  const bool same_order = c != nullptr && std::equal(perm, perm + N, c->perm.begin());
  s.diag.assign(nn, 0.0);
  s.scale.assign(nn, 0.0);
  const bool assembled = same_order && c->slot.size() == static_cast<size_t>(NZ) && c->Ap.size() == nn + 1;
  if (assembled) {
    s.Ax.resize(std::max<size_t>(1, static_cast<size_t>(c->Ap[nn])));
    for (int t = 0; t < NZ; ++t) {
      const int q = c->slot[static_cast<size_t>(t)];
      if (q == kOutOfRange) continue;
      const int pr = c->prow[static_cast<size_t>(t)], pc = c->pcol[static_cast<size_t>(t)];
      const double v = a[t];
      const double av = std::fabs(v);
      s.scale[static_cast<size_t>(pr)] = std::max(s.scale[static_cast<size_t>(pr)], av);
      s.scale[static_cast<size_t>(pc)] = std::max(s.scale[static_cast<size_t>(pc)], av);
      if (q == kDiagonal)
        s.diag[static_cast<size_t>(pr)] += v;
      else
        s.Ax[static_cast<size_t>(q)] = v;
    }
  } else {
    s.pinv.resize(nn);
    for (int k = 0; k < N; ++k) s.pinv[static_cast<size_t>(perm[k])] = k;
    s.Ap.assign(nn + 1, 0);
    for (int t = 0; t < NZ; ++t) {
      const int r = irn[t] - 1, col = icn[t] - 1;
      if (!in_range(N, r, col)) continue;
      const int pr = s.pinv[static_cast<size_t>(r)], pc = s.pinv[static_cast<size_t>(col)];
      if (pr != pc) ++s.Ap[static_cast<size_t>(std::max(pr, pc)) + 1];
    }
    for (size_t j = 0; j < nn; ++j) s.Ap[j + 1] += s.Ap[j];
    const size_t offdiag = static_cast<size_t>(s.Ap[nn]);
    s.Ai.resize(std::max<size_t>(1, offdiag));
    s.Ax.resize(std::max<size_t>(1, offdiag));
    s.fill.assign(s.Ap.begin(), s.Ap.end() - 1);
    if (same_order) {
      c->slot.assign(static_cast<size_t>(NZ), kOutOfRange);
      c->prow.assign(static_cast<size_t>(NZ), 0);
      c->pcol.assign(static_cast<size_t>(NZ), 0);
    }
    for (int t = 0; t < NZ; ++t) {
      const int r = irn[t] - 1, col = icn[t] - 1;
      if (!in_range(N, r, col)) continue;
      const int pr = s.pinv[static_cast<size_t>(r)], pc = s.pinv[static_cast<size_t>(col)];
      const double v = a[t];
      const double av = std::fabs(v);
      s.scale[static_cast<size_t>(pr)] = std::max(s.scale[static_cast<size_t>(pr)], av);
      s.scale[static_cast<size_t>(pc)] = std::max(s.scale[static_cast<size_t>(pc)], av);
      int q = kDiagonal;
      if (pr == pc) {
        s.diag[static_cast<size_t>(pr)] += v;
      } else {
        q = s.fill[static_cast<size_t>(std::max(pr, pc))]++;
        s.Ai[static_cast<size_t>(q)] = std::min(pr, pc);
        s.Ax[static_cast<size_t>(q)] = v;
      }
      if (same_order) {
        c->slot[static_cast<size_t>(t)] = q;
        c->prow[static_cast<size_t>(t)] = pr;
        c->pcol[static_cast<size_t>(t)] = pc;
      }
    }
    if (same_order) {
      c->Ap = s.Ap;
      c->Ai = s.Ai;
    }
  }
  const int* Ap = assembled ? c->Ap.data() : s.Ap.data();
  const int* Ai = assembled ? c->Ai.data() : s.Ai.data();

  // The elimination tree and the row patterns of L: the cached ones for this pattern and order, else computed
  // (into the cache when the order is the cached one).
  s.flag.resize(2 * nn);
  std::vector<int>& tree = same_order ? c->parent : s.parent;
  std::vector<int>& counts = same_order ? c->lnz : s.lnz;
  std::vector<int>& rp = same_order ? c->rp : s.rp;
  std::vector<int>& ri = same_order ? c->ri : s.ri;
  long long nnz_l = same_order ? c->nnz_l : -1;
  if (nnz_l < 0) {
    tree.resize(nn);
    counts.resize(nn);
    ldl::symbolic(N, Ap, Ai, tree.data(), counts.data(), s.flag.data());
    nnz_l = 0;
    for (size_t k = 0; k < nn; ++k) nnz_l += counts[k];
    if (nnz_l <= std::numeric_limits<int>::max()) {
      rp.resize(nn + 1);
      ri.resize(std::max<size_t>(1, static_cast<size_t>(nnz_l)));
      ldl::row_patterns(N, Ap, Ai, tree.data(), rp.data(), ri.data(), s.flag.data());
    }
    if (same_order) c->nnz_l = nnz_l;
    s.cache.largest_nnz_l = std::max(s.cache.largest_nnz_l, nnz_l);
  }
  const long long need_a = static_cast<long long>(NZ) + nnz_l + N;
  const long long need_iw = kHeader + 2LL * N + 1 + nnz_l;
  const long long cap = std::numeric_limits<int>::max();
  if (need_a > cap || need_iw > cap) {
    info[0] = -5;
    return;
  }
  if (*la < need_a) {
    info[0] = -4;
    info[1] = static_cast<int>(need_a);
    return;
  }
  if (*liw < need_iw) {
    info[0] = -3;
    info[1] = static_cast<int>(need_iw);
    return;
  }
  int* iw_perm = iw + kHeader;
  int* Lp = iw_perm + N;
  int* Li = Lp + N + 1;
  double* Lx = a + NZ;
  double* D = Lx + nnz_l;
  std::copy(perm, perm + N, iw_perm);
  Lp[0] = 0;
  for (int k = 0; k < N; ++k) Lp[k + 1] = Lp[k] + counts[static_cast<size_t>(k)];
  s.y.assign(nn, 0.0);
  s.fill.resize(nn);
  const int neg = ldl::numeric(N, Ap, Ai, s.Ax.data(), s.diag.data(), s.scale.data(),
                               kZeroPivot, Lp, rp.data(), ri.data(), Li, Lx, D, s.y.data(), s.fill.data());
  info[8] = static_cast<int>(nnz_l);  // real words used for the factors, as MA27's INFO(9)
  info[9] = static_cast<int>(need_iw);
  if (neg < 0) {
    info[0] = 3;  // rank deficient; INFO(2) is the rank found before the zero pivot
    info[1] = -neg - 1;
    return;
  }
  iw[0] = kMagic;
  iw[1] = N;
  iw[2] = static_cast<int>(nnz_l);
  iw[3] = NZ;
  *maxfrt = N;
  info[14] = neg;
}

void cheetah_ldl_ma27cd(int* n, double* a, int* /*la*/, int* iw, int* /*liw*/, double* w, int* maxfrt,
                        double* rhs, int* /*iw1*/, int* /*nsteps*/, int* /*icntl*/, double* /*cntl*/) {
  const int N = *n;
  if (N < 1) return;
  if (iw[0] != kMagic || iw[1] != N || *maxfrt < N) {
    // No factorization to solve with: a result nobody can mistake for a solution.
    std::fill(rhs, rhs + N, std::numeric_limits<double>::quiet_NaN());
    return;
  }
  const int* perm = iw + kHeader;
  const int* Lp = perm + N;
  const int* Li = Lp + N + 1;
  const double* Lx = a + iw[3];
  const double* D = Lx + iw[2];
  for (int k = 0; k < N; ++k) w[k] = rhs[perm[k]];
  ldl::solve(N, Lp, Li, Lx, D, w);
  for (int k = 0; k < N; ++k) rhs[perm[k]] = w[k];
}

}  // extern "C"

}  // namespace cheetah::rpc
