// The sparse LDL^T of sparse_ldl.h behind the MA27 calling convention, so that IPOPT can use it as its KKT
// solver ("linear_solver ldl" in config/rpc/*.yaml).
//
// Why: on the RPC problem (about 670 KKT rows) the work in MUMPS is mostly per-call overhead (option
// parsing, memory set-up, the analysis redone on every solve), not arithmetic.  IPOPT 3.11 as packaged by
// Debian can take MA27's four routines as function pointers (LSL_setMA27 in HSLLoader.h), with no HSL library
// present; these are our own routines with MA27's argument lists, not MA27.  This file does not include
// IPOPT; ipopt_adapter.cpp installs them.
//
// What follows MA27: the argument lists; 1-based triplets in either triangle, duplicates summed; INFO(1) = 0,
// 3 (singular: a zero pivot), -3 (LIW too small) or -4 (LA too small) with the size needed in INFO(2);
// INFO(5), INFO(6) the sizes of A and IW to allocate; INFO(15) the number of negative eigenvalues; all state
// in the caller's arrays (IKEEP, IW, A), so it is reentrant.  What differs: no threshold pivoting (CNTL(1) is
// ignored), the order is chosen at the first factorization from the values (zero-diagonal rows last) and then
// kept in IKEEP until the next analysis, and MAXFRT is N (the solve's workspace W holds one permuted vector).
// Each thread also keeps the orders and elimination trees of the last 16 patterns it factorized (keyed by the
// pattern's hash, size and zero-diagonal rows): IPOPT 3.11 re-runs the analysis at every solve, and the RPC's
// patterns repeat as the contact schedules cycle.
#pragma once

namespace cheetah::rpc {

// How IPOPT gets them (only inside our own IpoptApplications, not process-wide in effect): ipopt_adapter.h.

// The routines (same arguments as MA27ID/AD/BD/CD).
extern "C" {
void cheetah_ldl_ma27id(int* icntl, double* cntl);
void cheetah_ldl_ma27ad(int* n, int* nz, const int* irn, const int* icn, int* iw, int* liw, int* ikeep, int* iw1,
                        int* nsteps, int* iflag, int* icntl, double* cntl, int* info, double* ops);
void cheetah_ldl_ma27bd(int* n, int* nz, const int* irn, const int* icn, double* a, int* la, int* iw, int* liw,
                        int* ikeep, int* nsteps, int* maxfrt, int* iw1, int* icntl, double* cntl, int* info);
void cheetah_ldl_ma27cd(int* n, double* a, int* la, int* iw, int* liw, double* w, int* maxfrt, double* rhs,
                        int* iw1, int* nsteps, int* icntl, double* cntl);
}

}  // namespace cheetah::rpc
