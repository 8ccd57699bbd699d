// The Ipopt backend's options that exist for measurements only: the pivot
// formulation and the switches of its constraint-generation and phase tricks.
// Not part of the public IpoptBackendOptions (lpv/lmi/ipopt_solver.h); the
// LMI benchmark (bench/lmi) and the tests that compare a trick with its
// absence reach them here. docs/ipopt_backend.md has what each measured.
// Internal to solvers/ipopt.
#ifndef LPV_SOLVERS_IPOPT_IPOPT_OPTIONS_H_
#define LPV_SOLVERS_IPOPT_IPOPT_OPTIONS_H_

#include <memory>
#include <string>

#include "lpv/lmi/ipopt_solver.h"
#include "lpv/lmi/lmi_solver.h"

namespace lpv::ipopt_internal {

/// How an LMI becomes part of Ipopt's NLP.
///  - kBarrier (the product's): a sequence of smooth convex problems
///    min c'z - mu sum_b log det G_b(z) - mu sum_j log(R^2 - z_j^2), each
///    solved by Ipopt (exact gradient and Hessian) in coordinates rescaled at
///    the previous stage's point (its Hessian is I there: the barrier
///    Hessian's own condition, cond(G)^2, is out of double precision near
///    optima with singular blocks), stopped by the Newton decrement, mu
///    reduced by a predictor along the central path. The multipliers are the
///    Newton-corrected Z_b = mu G^{-1}(G - dG)G^{-1}: exactly dual feasible,
///    so the duality gap is known and ends the path.
///  - kPivots: an LMI G(z) >= 0 of size m becomes the m scalar constraints
///    d_j(G(z)) >= 0 on the pivots of G = L D L' (Gaussian elimination
///    without pivoting). On positive definite matrices the pivots are smooth
///    and concave (Vanderbei & Benson, "On formulating semidefinite
///    programming problems as smooth convex nonlinear optimization
///    problems", 1999); the iterates are kept positive definite (an
///    evaluation outside is refused, and Ipopt shortens its step). One Ipopt
///    solve per phase, but on all but small problems Ipopt's steps leave the
///    cone and are cut back to ~1/256 (docs/ipopt_backend.md): kept for
///    measurement.
/// Both start with a phase 1, max t s.t. G_b(z) >= t I with a box on z, that
/// is always feasible as an NLP: its optimum t* < 0 comes with multipliers
/// that form an infeasibility certificate; t* > 0 gives a strictly feasible
/// start.
enum class IpoptFormulation { kPivots, kBarrier };

/// Short name ("pivots", "barrier").
const char* IpoptFormulationName(IpoptFormulation f);

struct IpoptExperimentOptions {
  IpoptFormulation formulation = IpoptFormulation::kBarrier;
  /// After a constraint-generation round, start phase 2 from the most
  /// advanced centred point of the previous round's barrier path that is
  /// strictly inside the added LMIs, instead of phase 1 from the previous
  /// optimum (where they are violated) and phase 2 from its beginning.
  bool reuse_path = true;
  /// Constraint generation checks the inactive sampled LMIs already at
  /// every centred point of a round's phase-2 path whose duality gap is at
  /// most this, relative (gap <= this * (1 + |objective|)), ends the round
  /// at the first such point where some are violated and adds those (the
  /// next round then starts as after an optimum, see reuse_path), instead
  /// of running the round's path to the solve tolerance first. The last
  /// round always runs to the tolerance and is checked at its optimum. Used
  /// by the barrier formulation on problems with an objective (a
  /// feasibility problem ends in phase 1). 0: check only at optima. Must be
  /// finite and >= 0 (InputError).
  double early_gap = 0.1;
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
  /// generation (interior_step.h): LMIs binding with large multipliers end
  /// the path inside by less than the independent check's rounding
  /// allowance (lpv/lmi/verdict.h), and the point then fails it.
  bool interior_step = true;
};

/// Throws InputError (source "ipopt solver options") for a non-positive or
/// NaN variable_bound, a negative or infinite early_gap, or invalid solve
/// options (CheckSolveOptions).
void CheckIpoptOptions(const IpoptBackendOptions& o, const IpoptExperimentOptions& e,
                       const LmiSolveOptions& options);

/// The backend alone: Solve on every LMI, SolveSeparated with constraint
/// generation's rounds in its barrier path (separates_in_path()).
std::unique_ptr<LmiSolver> MakeIpoptBackend(const IpoptBackendOptions& o,
                                            const IpoptExperimentOptions& e = {});

/// lpv::MakeIpoptSolver (the backend under the constraint-generation layer with
/// o.constraint_generation) with the experiments' options.
std::unique_ptr<LmiSolver> MakeIpoptSolverWith(const IpoptBackendOptions& o,
                                               const IpoptExperimentOptions& e);

}  // namespace lpv::ipopt_internal

#endif  // LPV_SOLVERS_IPOPT_IPOPT_OPTIONS_H_
