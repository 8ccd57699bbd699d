// The Ipopt backend (solvers/ipopt): the library's own LMI solver, posing
// LMIs as smooth nonlinear programs for Ipopt 3.11 (Debian
// coinor-libipopt-dev; its KKT systems solved by a dense LDL' or MUMPS, see
// IpoptLinearSolver).
//
// Formulations (docs/ipopt_backend.md has what was measured and why the
// default):
//  - kBarrier (default): a sequence of smooth convex problems
//    min c'z - mu sum_b log det G_b(z) - mu sum_j log(R^2 - z_j^2), each
//    solved by Ipopt (exact gradient and Hessian) in coordinates rescaled at
//    the previous stage's point (its Hessian is I there: the barrier
//    Hessian's own condition, cond(G)^2, is out of double precision near
//    optima with singular blocks), stopped by the Newton decrement, mu
//    reduced by a predictor along the central path. The multipliers are the
//    Newton-corrected Z_b = mu G^{-1}(G - dG)G^{-1}: exactly dual feasible,
//    so the duality gap is known and ends the path.
//  - kPivots: an LMI G(z) >= 0 of size m becomes the m scalar constraints
//    d_j(G(z)) >= 0 on the pivots of G = L D L' (Gaussian elimination without
//    pivoting). On positive definite matrices the pivots are smooth and
//    concave (Vanderbei & Benson, "On formulating semidefinite programming
//    problems as smooth convex nonlinear optimization problems", 1999); the
//    iterates are kept positive definite (an evaluation outside is refused,
//    and Ipopt shortens its step). Exact first and second derivatives. One
//    Ipopt solve per phase, but on all but small problems Ipopt's steps leave
//    the cone and are cut back to ~1/256 (docs/ipopt_backend.md):
//    kept for measurement.
// Both start with a phase 1, max t s.t. G_b(z) >= t I with a box on z, that
// is always feasible as an NLP: its optimum t* < 0 comes with multipliers that
// form an infeasibility certificate; t* > 0 gives a strictly feasible start.
//
// Sampled LMIs (LmiRole::kSampled) are handled by constraint generation when
// there are more of them than `constraint_generation_threshold`.
//
// Thread safety: Ipopt 3.11's MUMPS keeps global state; every solve (whatever
// its linear solver) takes a
// process-wide lock, so concurrent Solve calls from several threads are safe
// and run one after the other.
//
// Process-wide effects of linking lpv (docs/ipopt_backend.md): Ipopt's
// CpuTime() and SysTime() are replaced by the monotonic wall clock and 0
// (Ipopt 3.11 calls getrusage around every algorithm step; that was 40 % of
// its time per iteration), so any Ipopt in the process reports elapsed time
// as CPU time and max_cpu_time limits elapsed time; and after the first
// dense solve, any Ipopt asking for linear_solver = ma27 gets lpv's dense
// LDL' (IpoptLinearSolver::kDense).
#ifndef LPV_LMI_IPOPT_SOLVER_H_
#define LPV_LMI_IPOPT_SOLVER_H_

#include <memory>

#include "lpv/lmi/lmi_solver.h"

namespace lpv {

enum class IpoptFormulation { kPivots, kBarrier };

/// Ipopt's linear solver for its KKT systems.
///  - kDense: LAPACK's Bunch-Kaufman LDL' of the dense matrix, handed to
///    Ipopt as its MA27 through its HSL loader (solvers/ipopt/dense_ma27.h;
///    no HSL code is involved). Side effect: from the first such solve on,
///    any Ipopt in the process that asks for linear_solver = ma27 gets it.
///  - kMumps: MUMPS, Ipopt's built-in solver.
///  - kAuto: kDense for KKT systems of at most kDenseKktLimit rows that are
///    at least 5 % dense (the barrier stages, whose Hessians are dense),
///    else kMumps. On the barrier stages kDense gives the same iterates to
///    rounding and less time per iteration (docs/ipopt_backend.md).
enum class IpoptLinearSolver { kAuto, kDense, kMumps };
/// Short name ("auto", "dense", "mumps").
const char* IpoptLinearSolverName(IpoptLinearSolver s);
/// Rows of Ipopt's KKT system (variables + 2 x constraints, a bound) up to
/// which kAuto may choose kDense.
constexpr int kDenseKktLimit = 3000;

/// Short name ("pivots", "barrier").
const char* IpoptFormulationName(IpoptFormulation f);

struct IpoptBackendOptions {
  IpoptFormulation formulation = IpoptFormulation::kBarrier;
  IpoptLinearSolver linear_solver = IpoptLinearSolver::kAuto;
  /// Box |z_j| <= variable_bound on the (reduced) decision scalars, part of
  /// the barrier of phase 1, and of phase 2 when its path without the box
  /// fails (an unbounded direction): it keeps the barrier subproblems bounded.
  /// A certificate found with the box active is not a certificate for the
  /// unbounded problem (the verdict layer rejects it), and a barrier optimum
  /// with some |z_j| >= variable_bound / 2 is reported as kDualInfeasible
  /// (objective unbounded below), so choose it well above the size of any
  /// solution of interest.
  double variable_bound = 1e6;
  /// Constraint generation is used when the problem has more sampled LMIs
  /// than this (0: always when there are sampled LMIs; negative: never).
  int constraint_generation_threshold = 64;
  /// Sampled LMIs in the first active set (evenly spaced) and at most added
  /// per constraint-generation round (the most violated, see
  /// constraint_generation_max_cosine); at least twice the size of the
  /// largest LMI is used.
  int constraint_generation_batch = 16;
  /// A round adds the violated LMIs in order of violation but skips each
  /// whose cut (the linearisation of its least eigenvalue at the round's
  /// point) has a normal at a cosine above this with that of an LMI already
  /// added: on a dense grid the most violated LMIs are neighbours with
  /// nearly the same cut. The skipped ones are checked again after the next
  /// round. 1: the `batch` most violated. Measured (docs/ipopt_backend.md):
  /// rate n = 16, N = 1000: 317 -> 66 LMIs active at the end, 745 -> 450
  /// Ipopt iterations; flat between 0.7 and 0.9. Must be in (0, 1]
  /// (InputError).
  double constraint_generation_max_cosine = 0.8;
  /// After a constraint-generation round, start phase 2 from the most
  /// advanced centred point of the previous round's barrier path that is
  /// strictly inside the added LMIs, instead of phase 1 from the previous
  /// optimum (where they are violated) and phase 2 from its beginning.
  bool constraint_generation_reuse_path = true;
  /// Constraint generation checks the inactive sampled LMIs already at
  /// every centred point of a round's phase-2 path whose duality gap is at
  /// most this, relative (gap <= this * (1 + |objective|)), ends the round
  /// at the first such point where some are violated and adds those (the
  /// next round then starts as after an optimum, see
  /// constraint_generation_reuse_path), instead of running the round's
  /// path to the solve tolerance first. The last round always runs to the
  /// tolerance and is checked at its optimum. Used by the barrier
  /// formulation on problems with an objective (a feasibility problem ends
  /// in phase 1). 0: check only at optima. Must be finite and >= 0
  /// (InputError).
  double constraint_generation_early_gap = 0.1;
  /// Phase 1 leaves out the blocks of epigraph scalars (a scalar whose
  /// coefficient is definite, of one sign, in every block it appears in,
  /// such as the t of max t s.t. N(x) - t I >= 0) and then moves those
  /// scalars until their blocks are inside by phase 1's margin. With them
  /// in, phase 1's barrier centres lie at the box |z| ~ variable_bound and
  /// Ipopt spends 17-18 iterations getting there (docs/ipopt_backend.md).
  bool phase1_epigraph_split = true;
  /// Barrier formulation: after an optimum of a problem with an objective f,
  /// move the point towards the last barrier path's start, raising f by at
  /// most 0.1 * tolerance * (1 + |f|), when that raises the least scaled
  /// slack over all LMIs and violates no LMI left out by constraint
  /// generation (solvers/ipopt/interior_step.h): LMIs binding with large
  /// multipliers end the path inside by less than the independent check's
  /// rounding allowance (lpv/lmi/verdict.h), and the point then fails it.
  bool interior_step = true;
};

/// An Ipopt-backed LmiSolver. Options are checked by Solve (InputError for a
/// non-positive or NaN variable_bound or batch, a max_cosine outside (0, 1],
/// a negative or infinite early_gap).
std::unique_ptr<LmiSolver> MakeIpoptSolver(const IpoptBackendOptions& options = {});

}  // namespace lpv

#endif  // LPV_LMI_IPOPT_SOLVER_H_
