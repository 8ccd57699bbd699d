// The Ipopt backend (solvers/ipopt): the library's own LMI solver, posing
// LMIs as smooth nonlinear programs for Ipopt 3.11 (Debian
// coinor-libipopt-dev; its KKT systems solved by a dense LDL' or MUMPS, see
// IpoptLinearSolver).
//
// The formulation: a barrier path, a sequence of smooth convex problems
// min c'z - mu sum_b log det G_b(z) - mu sum_j log(R^2 - z_j^2), each solved
// by Ipopt (exact gradient and Hessian) in coordinates rescaled at the
// previous stage's point, stopped by the Newton decrement, mu reduced by a
// predictor along the central path; its multipliers are exactly dual
// feasible, so the duality gap is known and ends the path. It starts with a
// phase 1, max t s.t. G_b(z) >= t I with a box on z: its optimum t* < 0 comes
// with multipliers that form an infeasibility certificate; t* > 0 gives a
// strictly feasible start. (docs/ipopt_backend.md has what was measured, the
// formulations and switches kept for measurement included: those are
// solvers/ipopt/ipopt_options.h, not options of the product.)
//
// Sampled LMIs (LmiRole::kSampled) are handled by constraint generation
// (lpv/lmi/constraint_generation.h) when there are more of them than
// `constraint_generation.threshold`: the layer hands the backend its oracle,
// and the backend runs the rounds inside its barrier path (it checks the
// inactive LMIs at centred points too and starts a round from a point of the
// last round's path).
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

#include "lpv/lmi/constraint_generation.h"
#include "lpv/lmi/lmi_solver.h"

namespace lpv {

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

struct IpoptBackendOptions {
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
  /// Constraint generation on the sampled LMIs (on by default above 64 of
  /// them; threshold < 0: never).
  ConstraintGenerationOptions constraint_generation;
};

/// An Ipopt-backed LmiSolver under the constraint-generation layer
/// (MakeConstraintGenerationSolver with options.constraint_generation).
/// Options are checked by Solve (InputError for a non-positive or NaN
/// variable_bound, a non-positive batch, a max_cosine outside (0, 1]).
std::unique_ptr<LmiSolver> MakeIpoptSolver(const IpoptBackendOptions& options = {});

}  // namespace lpv

#endif  // LPV_LMI_IPOPT_SOLVER_H_
