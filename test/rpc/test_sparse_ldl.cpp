// The KKT solver behind IPOPT's MA27 interface (rpc/kkt_ma27.h, rpc/sparse_ldl.h), against dense Eigen:
// solutions and inertia of random KKT systems, duplicates and either triangle, the singular report, the
// memory negotiation (-3 / -4), the order (zero-diagonal rows last), the factorization and solve equal bit for
// bit to the textbook loops, and the two KKT solvers giving IPOPT the same optimum on every rpc-bench instance.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "../../apps/rpc-bench/bench_instances.h"
#include "rpc/ipopt_adapter.h"
#include "rpc/kkt_ma27.h"
#include "rpc/rpc_solver.h"
#include "rpc/sparse_ldl.h"

namespace cheetah::rpc {
namespace {

// A symmetric matrix as MA27 triplets (1-based).
struct Triplets {
  int n = 0;
  std::vector<int> irn, icn;
  std::vector<double> a;
  void add(int r, int c, double v) {
    irn.push_back(r + 1);
    icn.push_back(c + 1);
    a.push_back(v);
  }
  Eigen::MatrixXd dense() const {
    Eigen::MatrixXd m = Eigen::MatrixXd::Zero(n, n);
    for (size_t t = 0; t < a.size(); ++t) {
      const int r = irn[t] - 1, c = icn[t] - 1;
      m(r, c) += a[t];
      if (r != c) m(c, r) += a[t];
    }
    return m;
  }
};

// A KKT matrix [H + Sigma, J^T; J, 0] with n_x variables and n_c constraints: sparse H (indefinite when
// `indefinite`), J of full row rank (a diagonal band plus random entries).  Some entries are split into
// duplicates and some are given in the upper triangle, as IPOPT may.
Triplets random_kkt(int n_x, int n_c, bool indefinite, std::mt19937* rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> pick_x(0, n_x - 1);
  Triplets t;
  t.n = n_x + n_c;
  auto add_sym = [&](int r, int c, double v) {
    if (u(*rng) > 0.5) {  // a duplicate: the value in two parts
      t.add(r, c, 0.25 * v);
      t.add(r, c, 0.75 * v);
    } else if (u(*rng) > 0.0) {
      t.add(c, r, v);  // upper triangle
    } else {
      t.add(r, c, v);
    }
  };
  for (int i = 0; i < n_x; ++i) add_sym(i, i, indefinite && i % 5 == 0 ? -0.5 : 2.0 + u(*rng));
  for (int e = 0; e < 2 * n_x; ++e) {
    const int r = pick_x(*rng), c = pick_x(*rng);
    if (r > c) add_sym(r, c, 0.3 * u(*rng));
  }
  for (int j = 0; j < n_c; ++j) {
    add_sym(n_x + j, j % n_x, 1.5 + 0.2 * u(*rng));
    for (int e = 0; e < 3; ++e) add_sym(n_x + j, pick_x(*rng), u(*rng));
    t.add(n_x + j, n_x + j, 0.0);  // the constraint block's diagonal, present with zero value (IPOPT's delta_c)
  }
  return t;
}

struct Ma27 {
  int icntl[30];
  double cntl[5];
  int info[20];
  std::vector<int> ikeep, iw, iw1;
  std::vector<double> a;
  int nsteps = 0, maxfrt = 0;
  int liw = 0, la = 0;

  Ma27() { cheetah_ldl_ma27id(icntl, cntl); }

  // Analysis, then memory as IPOPT sizes it (INFO(5), INFO(6) times 5).  Returns INFO(1).
  int analyse(Triplets& t) {
    int n = t.n, nz = static_cast<int>(t.a.size()), iflag = 0;
    double ops = 0.0;
    ikeep.assign(3 * static_cast<size_t>(n), 0);
    iw1.assign(2 * static_cast<size_t>(n), 0);
    liw = 2 * nz + 3 * n + 1;
    iw.assign(static_cast<size_t>(liw), 0);
    cheetah_ldl_ma27ad(&n, &nz, t.irn.data(), t.icn.data(), iw.data(), &liw, ikeep.data(), iw1.data(), &nsteps,
                       &iflag, icntl, cntl, info, &ops);
    liw = 5 * info[5];
    la = std::max(nz, 5 * info[4]);
    iw.assign(static_cast<size_t>(liw), 0);
    a.assign(static_cast<size_t>(la), 0.0);
    return info[0];
  }
  int factor(Triplets& t) {
    int n = t.n, nz = static_cast<int>(t.a.size());
    std::copy(t.a.begin(), t.a.end(), a.begin());
    cheetah_ldl_ma27bd(&n, &nz, t.irn.data(), t.icn.data(), a.data(), &la, iw.data(), &liw, ikeep.data(), &nsteps,
                       &maxfrt, iw1.data(), icntl, cntl, info);
    return info[0];
  }
  Eigen::VectorXd solve(const Eigen::VectorXd& b) {
    int n = static_cast<int>(b.size());
    std::vector<double> w(static_cast<size_t>(std::max(1, maxfrt)));
    std::vector<int> iw1s(static_cast<size_t>(std::max(1, nsteps)));
    Eigen::VectorXd x = b;
    cheetah_ldl_ma27cd(&n, a.data(), &la, iw.data(), &liw, w.data(), &maxfrt, x.data(), iw1s.data(), &nsteps,
                       icntl, cntl);
    return x;
  }
};

int negative_eigenvalues(const Eigen::MatrixXd& m) {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(m);
  int neg = 0;
  for (int i = 0; i < m.rows(); ++i) neg += es.eigenvalues()[i] < 0.0 ? 1 : 0;
  return neg;
}

TEST(SparseLdl, RandomKktSystemsSolveWithTheRightInertia) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 40; ++trial) {
    const int n_x = 8 + trial % 23, n_c = 1 + (trial * 7) % std::max(1, n_x - 2);
    Triplets t = random_kkt(n_x, n_c, trial % 2 == 1, &rng);
    const Eigen::MatrixXd A = t.dense();
    Ma27 s;
    ASSERT_EQ(s.analyse(t), 0);
    ASSERT_EQ(s.factor(t), 0) << "trial " << trial << " INFO(2) " << s.info[1];
    EXPECT_EQ(s.info[14], negative_eigenvalues(A)) << "trial " << trial;
    Eigen::VectorXd b = Eigen::VectorXd::NullaryExpr(t.n, [&] { return std::uniform_real_distribution<>(-1, 1)(rng); });
    const Eigen::VectorXd x = s.solve(b);
    EXPECT_LT((A * x - b).norm(), 1e-9 * (1.0 + A.norm() * x.norm())) << "trial " << trial;
    // Refactorizing new values with the kept order, and a second right-hand side.
    for (double& v : t.a) v *= 1.5;
    ASSERT_EQ(s.factor(t), 0);
    const Eigen::VectorXd x2 = s.solve(b);
    EXPECT_LT((1.5 * A * x2 - b).norm(), 1e-9 * (1.0 + A.norm() * x2.norm()));
  }
}

// The textbook up-looking LDL^T (the elimination-tree walk inside the factorization, one update at a time),
// as the library had it before the row patterns were precomputed and the updates paired: the faster code must
// give the same factors and solutions bit for bit, or every closed-loop result would move.
int reference_numeric(int n, const int* Ap, const int* Ai, const double* Ax, const double* diag, const int* Lp,
                      const int* parent, int* Li, double* Lx, double* D) {
  std::vector<double> y(static_cast<size_t>(n), 0.0);
  std::vector<int> pattern(static_cast<size_t>(n)), flag(static_cast<size_t>(n)), fill(static_cast<size_t>(n));
  int negative = 0;
  for (int k = 0; k < n; ++k) {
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
    D[k] = d;
    if (d < 0.0) ++negative;
  }
  return negative;
}

TEST(SparseLdl, FactorsAndSolvesBitForBitAsTheTextbookLoop) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 30; ++trial) {
    const int n_x = 10 + 7 * trial, n_c = 1 + (trial * 5) % (n_x / 2);
    const Triplets t = random_kkt(n_x, n_c, trial % 2 == 1, &rng);
    const int n = t.n;
    // The upper triangle by columns in the given order (constraints last), duplicates kept; delta_c on the
    // constraint block so that every pivot is nonzero.
    std::vector<int> Ap(static_cast<size_t>(n) + 1, 0), Ai;
    std::vector<double> Ax, diag(static_cast<size_t>(n), 0.0);
    for (size_t e = 0; e < t.a.size(); ++e)
      if (t.irn[e] != t.icn[e]) ++Ap[static_cast<size_t>(std::max(t.irn[e], t.icn[e]))];
    for (int j = 0; j < n; ++j) Ap[j + 1] += Ap[j];
    Ai.resize(static_cast<size_t>(Ap[n]));
    Ax.resize(static_cast<size_t>(Ap[n]));
    std::vector<int> next(Ap.begin(), Ap.end() - 1);
    for (size_t e = 0; e < t.a.size(); ++e) {
      const int r = t.irn[e] - 1, c = t.icn[e] - 1;
      if (r == c) {
        diag[r] += t.a[e];
      } else {
        const int q = next[std::max(r, c)]++;
        Ai[q] = std::min(r, c);
        Ax[q] = t.a[e];
      }
    }
    for (int j = n_x; j < n; ++j) diag[j] -= 1e-8;
    std::vector<int> parent(static_cast<size_t>(n)), counts(static_cast<size_t>(n)), work(2 * static_cast<size_t>(n));
    ldl::symbolic(n, Ap.data(), Ai.data(), parent.data(), counts.data(), work.data());
    std::vector<int> Lp(static_cast<size_t>(n) + 1, 0);
    for (int k = 0; k < n; ++k) Lp[k + 1] = Lp[k] + counts[k];
    const size_t nnz = static_cast<size_t>(std::max(1, Lp[n]));
    std::vector<int> Rp(static_cast<size_t>(n) + 1), Ri(nnz);
    ASSERT_EQ(ldl::row_patterns(n, Ap.data(), Ai.data(), parent.data(), Rp.data(), Ri.data(), work.data()), Lp[n]);

    std::vector<int> Li_ref(nnz), Li(nnz), fill(static_cast<size_t>(n));
    std::vector<double> Lx_ref(nnz), Lx(nnz), D_ref(static_cast<size_t>(n)), D(static_cast<size_t>(n));
    std::vector<double> y(static_cast<size_t>(n), 0.0), scale(static_cast<size_t>(n), 1.0);
    const int neg_ref = reference_numeric(n, Ap.data(), Ai.data(), Ax.data(), diag.data(), Lp.data(), parent.data(),
                                          Li_ref.data(), Lx_ref.data(), D_ref.data());
    const int neg = ldl::numeric(n, Ap.data(), Ai.data(), Ax.data(), diag.data(), scale.data(), 0.0, Lp.data(),
                                 Rp.data(), Ri.data(), Li.data(), Lx.data(), D.data(), y.data(), fill.data());
    ASSERT_EQ(neg, neg_ref) << "trial " << trial;
    EXPECT_EQ(Li, Li_ref) << "trial " << trial;
    EXPECT_EQ(0, std::memcmp(Lx.data(), Lx_ref.data(), sizeof(double) * static_cast<size_t>(Lp[n]))) << "trial " << trial;
    EXPECT_EQ(0, std::memcmp(D.data(), D_ref.data(), sizeof(double) * static_cast<size_t>(n))) << "trial " << trial;
    for (double v : y) EXPECT_EQ(v, 0.0);  // the workspace is left zero for the next factorization

    // The solve against the textbook loops: forward, diagonal, backward.
    std::vector<double> x(static_cast<size_t>(n));
    for (double& v : x) v = std::uniform_real_distribution<>(-1, 1)(rng);
    std::vector<double> x_ref = x;
    for (int j = 0; j < n; ++j)
      for (int p = Lp[j]; p < Lp[j + 1]; ++p) x_ref[Li_ref[p]] -= Lx_ref[p] * x_ref[j];
    for (int j = 0; j < n; ++j) x_ref[j] /= D_ref[j];
    for (int j = n - 1; j >= 0; --j)
      for (int p = Lp[j]; p < Lp[j + 1]; ++p) x_ref[j] -= Lx_ref[p] * x_ref[Li_ref[p]];
    ldl::solve(n, Lp.data(), Li.data(), Lx.data(), D.data(), x.data());
    EXPECT_EQ(0, std::memcmp(x.data(), x_ref.data(), sizeof(double) * static_cast<size_t>(n))) << "trial " << trial;
  }
}

// The order and tree are reused on this thread for a repeated pattern (IPOPT re-analyses at every solve);
// another pattern of the same size and non-zero count, or other zero-diagonal rows, must not reuse them.
TEST(SparseLdl, ReusedOrderFollowsThePatternAndTheZeroDiagonal) {
  Triplets a, b;
  a.n = b.n = 6;
  for (int i = 0; i < 4; ++i) {
    a.add(i, i, 2.0 + i);
    b.add(i, i, 2.0 + i);
  }
  // Same entry count, other positions: A couples constraint 4 to x0, x1 and 5 to x2, x3; B the reverse.
  a.add(4, 0, 1.0); a.add(4, 1, 1.0); a.add(5, 2, 1.0); a.add(5, 3, 1.0);
  b.add(4, 2, 1.0); b.add(4, 3, 1.0); b.add(5, 0, 1.0); b.add(5, 1, 1.0);
  a.add(1, 0, 0.5); b.add(3, 2, 0.5);
  for (Triplets* t : {&a, &b}) {
    t->add(4, 4, 0.0);
    t->add(5, 5, 0.0);
  }
  const Eigen::VectorXd rhs = Eigen::VectorXd::LinSpaced(6, 1.0, 2.0);
  for (int round = 0; round < 2; ++round)
    for (Triplets* t : {&a, &b, &a}) {
      Ma27 s;
      ASSERT_EQ(s.analyse(*t), 0);
      ASSERT_EQ(s.factor(*t), 0);
      EXPECT_EQ(s.info[14], 2);
      const Eigen::MatrixXd A = t->dense();
      EXPECT_LT((A * s.solve(rhs) - rhs).norm(), 1e-12);
    }
  // The same pattern with delta_c on the constraint block at the first factorization: no zero diagonal,
  // another order (every row in one group); the solution is still right.
  Triplets c = a;
  c.a[c.a.size() - 2] = c.a[c.a.size() - 1] = -0.5;
  Ma27 s;
  ASSERT_EQ(s.analyse(c), 0);
  ASSERT_EQ(s.factor(c), 0);
  EXPECT_EQ(s.ikeep[6 + 4] + s.ikeep[6 + 5], 0);  // neither row marked as zero-diagonal
  EXPECT_LT((c.dense() * s.solve(rhs) - rhs).norm(), 1e-12);
}

TEST(SparseLdl, ZeroDiagonalRowsAreOrderedLast) {
  std::mt19937 rng(3);
  Triplets t = random_kkt(12, 5, false, &rng);
  Ma27 s;
  ASSERT_EQ(s.analyse(t), 0);
  ASSERT_EQ(s.factor(t), 0);
  // IKEEP holds the order (new -> old): the five constraint rows (old 12..16) come last.
  for (int k = 12; k < 17; ++k) EXPECT_GE(s.ikeep[static_cast<size_t>(k)], 12) << "position " << k;
  for (int k = 0; k < 12; ++k) EXPECT_LT(s.ikeep[static_cast<size_t>(k)], 12) << "position " << k;
}

TEST(SparseLdl, RankDeficientConstraintsAreReportedSingular) {
  // Two identical constraint rows: J has rank 1, the KKT matrix is singular.
  Triplets t;
  t.n = 4;
  t.add(0, 0, 2.0);
  t.add(1, 1, 3.0);
  t.add(2, 0, 1.0);
  t.add(2, 1, 1.0);
  t.add(3, 0, 1.0);
  t.add(3, 1, 1.0);
  t.add(2, 2, 0.0);
  t.add(3, 3, 0.0);
  Ma27 s;
  ASSERT_EQ(s.analyse(t), 0);
  EXPECT_EQ(s.factor(t), 3);
  EXPECT_EQ(s.info[1], 3);  // the rank found before the zero pivot
  // No factorization to solve with: the result is NaN, not a number that looks like a solution.
  const Eigen::VectorXd x = s.solve(Eigen::VectorXd::Ones(4));
  EXPECT_TRUE(x.array().isNaN().all());
  // With IPOPT's delta_c on the constraint block, the same matrix factorizes with inertia (2, 2).
  t.a[6] = t.a[7] = -1e-8;
  EXPECT_EQ(s.factor(t), 0);
  EXPECT_EQ(s.info[14], 2);
}

TEST(SparseLdl, TooLittleMemoryIsNegotiatedAsMa27Does) {
  std::mt19937 rng(11);
  Triplets t = random_kkt(20, 8, false, &rng);
  Ma27 s;
  ASSERT_EQ(s.analyse(t), 0);
  const int nz = static_cast<int>(t.a.size());
  // LA below the need: -4 with the size needed in INFO(2); the values given are left untouched.
  s.la = nz + 1;
  s.a.assign(static_cast<size_t>(s.la), 0.0);
  EXPECT_EQ(s.factor(t), -4);
  const int need_a = s.info[1];
  EXPECT_GT(need_a, nz);
  for (int k = 0; k < nz; ++k) EXPECT_EQ(s.a[static_cast<size_t>(k)], t.a[static_cast<size_t>(k)]);
  s.la = need_a;
  s.a.assign(static_cast<size_t>(s.la), 0.0);
  // LIW below the need: -3.
  s.liw = 5;
  s.iw.assign(5, 0);
  EXPECT_EQ(s.factor(t), -3);
  s.liw = s.info[1];
  s.iw.assign(static_cast<size_t>(s.liw), 0);
  ASSERT_EQ(s.factor(t), 0);
  const Eigen::MatrixXd A = t.dense();
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(t.n, -1.0, 2.0);
  EXPECT_LT((A * s.solve(b) - b).norm(), 1e-9 * (1.0 + A.norm()));
}

TEST(SparseLdl, BadArgumentsGetMa27ErrorCodes) {
  Triplets t;
  t.n = 3;
  t.add(0, 0, 1.0);
  t.add(1, 1, 1.0);
  t.add(2, 2, 1.0);
  t.add(5, 0, 1.0);  // row 6 of a 3x3 matrix: ignored, with a warning
  Ma27 s;
  EXPECT_EQ(s.analyse(t), 1);
  EXPECT_EQ(s.info[1], 1);
  ASSERT_EQ(s.factor(t), 0);
  EXPECT_EQ(s.solve(Eigen::Vector3d(1, 2, 3)), Eigen::Vector3d(1, 2, 3));
  int n = 0, nz = 0, iflag = 0, nsteps = 0, liw = 1, iw = 0, ikeep = 0, iw1 = 0, info[20];
  double ops = 0.0;
  cheetah_ldl_ma27ad(&n, &nz, nullptr, nullptr, &iw, &liw, &ikeep, &iw1, &nsteps, &iflag, s.icntl, s.cntl, info,
                     &ops);
  EXPECT_EQ(info[0], -1);
  // A NaN value is a zero pivot, not a factorization.
  t.a[1] = std::nan("");
  EXPECT_EQ(s.factor(t), 3);
}

TEST(SparseLdl, BothKktSolversGiveIpoptTheSameOptimum) {
  RpcSolverOptions opt;
  opt.max_cpu_time_s = 5.0;  // no time limit in a test: the machine is shared
  RpcSolverOptions opt_mumps = opt;
  opt_mumps.linear_solver = "mumps";
  ASSERT_EQ(opt.linear_solver, "ldl");
  RpcNlpSolver ldl(4, 16, opt), mumps(4, 16, opt_mumps);
  for (const auto& sc : bench::bench_scenarios()) {
    RpcInstance inst = bench::make_bench_instance(sc);
    RpcSolution a, b;
    // The "ldl" solver factorizes with our LDL^T (through IPOPT's MA27 slot), the "mumps" one never does; no
    // MA27 call is passed on or refused (those would be another application's).
    const Ma27HookCounts c0 = ma27_hook_counts();
    ASSERT_TRUE(ldl.solve(inst.problem, nullptr, &a)) << ldl.last_error();
    const Ma27HookCounts c1 = ma27_hook_counts();
    ASSERT_TRUE(mumps.solve(inst.problem, nullptr, &b)) << mumps.last_error();
    const Ma27HookCounts c2 = ma27_hook_counts();
    EXPECT_GE(c1.ours - c0.ours, static_cast<uint64_t>(a.iterations)) << sc.name;  // one or more per iteration
    EXPECT_EQ(c2.ours, c1.ours) << sc.name;
    EXPECT_EQ(c2.forwarded + c2.refused, c0.forwarded + c0.refused) << sc.name;
    EXPECT_EQ(a.status, SolveStatus::kSuccess) << sc.name;
    EXPECT_EQ(b.status, SolveStatus::kSuccess) << sc.name;
    EXPECT_NEAR(a.cost, b.cost, 1e-7 * std::max(1.0, std::fabs(b.cost))) << sc.name;
    EXPECT_LE(std::abs(a.iterations - b.iterations), 1) << sc.name;
    for (int k = 0; k <= inst.problem.num_segments(); ++k)
      EXPECT_LT((a.x[static_cast<size_t>(k)] - b.x[static_cast<size_t>(k)]).norm(), 1e-5) << sc.name << " k=" << k;
  }
}

}  // namespace
}  // namespace cheetah::rpc
