// A dense symmetric indefinite solver behind the MA27 calling interface, for
// Ipopt's KKT systems (issue 3: Ipopt's per-iteration cost on small LMIs).
//
// Ipopt 3.11 (Debian coinor-libipopt1v5) is built with one linear solver,
// MUMPS, and with the HSL loader, whose LSL_setMA27 hands Ipopt the MA27
// entry points to use for linear_solver = ma27 (otherwise it would dlopen a
// libhsl.so). InstallDenseMa27() passes it the functions below, once per
// process: from then on every Ipopt in the process that asks for ma27 gets
// this solver (no HSL code is involved).
//
// The barrier stages of the LMI backend have dense Hessians and no
// constraints, so their KKT matrix is a dense n x n symmetric matrix; MUMPS
// spends most of its time on such matrices in per-call bookkeeping
// (docs/ipopt_backend.md). Here the matrix is assembled densely from
// Ipopt's triplets. When its diagonal is positive it is first factored by
// Cholesky (Eigen's blocked kernels, in the library's vector units: the
// barrier stages' matrices are positive definite); when that fails or meets
// a pivot at roundoff level, and otherwise, by LAPACK's Bunch-Kaufman LDL'
// (dsytrf): backward stable, with 1x1 and 2x2 pivots, and its inertia (the
// number of negative eigenvalues, which Ipopt's inertia correction needs) is
// read off the block diagonal D by Sylvester's law. Work is O(n^3/3) per
// factorisation and O(n^2) memory: for dense, moderate systems only (the
// backend picks MUMPS for large or sparse ones).
//
// The MA27 semantics kept (what Ipopt's Ma27TSolverInterface reads):
//  - ma27ad (analysis): INFO(1) = 0, or 1 when indices are out of range
//    (those entries are ignored, as MA27 does; INFO(2) = their count);
//    INFO(5) = the real workspace LA and INFO(6) = the integer workspace
//    LIW that the factorisation needs; NSTEPS = 1.
//  - ma27bd (factorisation): A(1..NZ) holds the entries (duplicates are
//    summed, either triangle); the dense factor is written after them.
//    INFO(1) = 0; -4 (LA too small, INFO(2) = the LA needed); -3 (LIW too
//    small, INFO(2) = the LIW needed); 3 when a pivot is numerically zero
//    (|d| <= 1e-16 n max|a_ij|), with INFO(2) = the rank found; -1 when
//    LAPACK rejects its arguments or a pivot is not finite. INFO(15) =
//    the number of negative eigenvalues; INFO(12), INFO(13) = 0 (no
//    compressions); MAXFRT = 1.
//  - ma27cd (solve): RHS is overwritten by the solution.
// CNTL and ICNTL are accepted and ignored (Bunch-Kaufman's pivot threshold
// is fixed). No global state but an atomic counter: thread safe.
#ifndef LPV_SOLVERS_IPOPT_DENSE_MA27_H_
#define LPV_SOLVERS_IPOPT_DENSE_MA27_H_

extern "C" {

/// Default controls: ICNTL(1..30) = 0, CNTL(1..5) = 0 except CNTL(1) = 0.1.
void lpv_dense_ma27id(int* icntl, double* cntl);

/// Analysis of an n x n matrix with nz entries at (irn[k], icn[k]), 1-based.
/// iw, liw, ikeep, iw1, icntl, cntl are not used; info has 20 entries.
void lpv_dense_ma27ad(int* n, int* nz, const int* irn, const int* icn, int* iw, int* liw,
                      int* ikeep, int* iw1, int* nsteps, int* iflag, int* icntl, double* cntl,
                      int* info, double* ops);

/// Factorisation of the entries a[0..nz) in a (length *la) and iw (length
/// *liw); see the file comment for INFO.
void lpv_dense_ma27bd(int* n, int* nz, const int* irn, const int* icn, double* a, int* la,
                      int* iw, int* liw, int* ikeep, int* nsteps, int* maxfrt, int* iw1,
                      int* icntl, double* cntl, int* info);

/// Solves with the factor left in a and iw by lpv_dense_ma27bd; rhs (length
/// n) is overwritten by the solution. w, maxfrt, iw1, nsteps, icntl and
/// cntl are unused.
void lpv_dense_ma27cd(int* n, double* a, int* la, int* iw, int* liw, double* w, int* maxfrt,
                      double* rhs, int* iw1, int* nsteps, int* icntl, double* cntl);

/// Number of factorisations done by lpv_dense_ma27bd in this process.
long lpv_dense_ma27_factorizations();

}  // extern "C"

namespace lpv::ipopt_internal {

/// Makes the functions above Ipopt's MA27 (LSL_setMA27), once per process;
/// thread safe.
void InstallDenseMa27();

}  // namespace lpv::ipopt_internal

#endif  // LPV_SOLVERS_IPOPT_DENSE_MA27_H_
