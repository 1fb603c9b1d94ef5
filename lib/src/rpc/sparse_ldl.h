// Sparse LDL^T factorization without pivoting, for the symmetric indefinite KKT systems of IPOPT's
// interior-point steps (see kkt_ma27.h for how IPOPT reaches it).
//
// A symmetric matrix is given by its diagonal and by its strictly upper triangle in compressed columns, after
// a symmetric permutation that makes a factorization without pivoting possible: the KKT rows whose diagonal is
// zero (the constraint rows) are eliminated after the rows with a nonzero diagonal (variables and slacks),
// each group in approximate-minimum-degree order (SuiteSparse CAMD, see order_primal_first).  Every pivot is
// then a diagonal entry of a Schur complement; by Sylvester's law of inertia, the count of negative pivots of
// a completed factorization is the number of negative eigenvalues, which IPOPT's inertia correction needs.
// A pivot below tolerance stops the factorization: the matrix is reported singular.
//
// The factorization is up-looking (row k of L from a sparse triangular solve along the elimination tree);
// every array is the caller's, so a factorization may live in memory IPOPT owns.
#pragma once

namespace cheetah::rpc::ldl {

// Elimination tree and column counts of L.  Ap (n+1), Ai: the strictly upper triangle by columns (row
// indices < column; duplicates allowed).  Out: parent[k] (-1 at a root), Lnz[k] = nonzeros of column k of L
// below the diagonal.  work: n ints.
void symbolic(int n, const int* Ap, const int* Ai, int* parent, int* Lnz, int* work);

// The pattern of every row of L, in the order numeric() eliminates its columns (each after the columns it
// depends on): row k's columns i < k are Ri[Rp[k]] ... Ri[Rp[k+1] - 1].  It depends on the pattern only, so
// it is computed once per pattern and order.  Ap, Ai as for symbolic, parent from it.  Out: Rp (n+1), Ri
// (nnz(L), the sum of symbolic's counts).  work: 2n ints.  Returns nnz(L).
int row_patterns(int n, const int* Ap, const int* Ai, const int* parent, int* Rp, int* Ri, int* work);

// Numeric factorization A = L D L^T with L unit lower triangular.  Ax: values of the upper triangle (same
// layout as Ai, duplicates summed), diag[k]: diagonal of A.  Lp (n+1): column pointers of L from symbolic's
// counts; Rp, Ri: row_patterns of the same Ap, Ai.  Out: Li, Lx (column k of L below the diagonal, rows
// increasing), D.  A pivot is zero when |d_k| <= zero_tol * scale[k] or not finite (scale[k]: the size of row
// k of A, e.g. its largest entry).  Workspace: y (n doubles, all zero on entry; zero again on a completed
// factorization), fill (n ints).  Returns the number of negative pivots, or -(k + 1) when pivot k is zero.
int numeric(int n, const int* Ap, const int* Ai, const double* Ax, const double* diag, const double* scale,
            double zero_tol, const int* Lp, const int* Rp, const int* Ri, int* Li, double* Lx, double* D,
            double* y, int* fill);

// Solves L D L^T x = b in place (x holds b on entry).
void solve(int n, const int* Lp, const int* Li, const double* Lx, const double* D, double* x);

// Fill-reducing order for a factorization without pivoting: rows with delayed[i] != 0 (zero diagonal) after
// all others, each group in CAMD's approximate-minimum-degree order.  Ap, Ai: the pattern of A by columns
// (either triangle or both, diagonal and duplicates allowed).  Out: perm[new] = old.  lnz (optional): CAMD's
// estimate of the nonzeros of L.  Returns false if CAMD rejects the input or runs out of memory.
bool order_primal_first(int n, const int* Ap, const int* Ai, const int* delayed, int* perm, double* lnz);

}  // namespace cheetah::rpc::ldl
