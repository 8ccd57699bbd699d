// Constraint generation over any LmiSolver: the sampled LMIs
// (LmiRole::kSampled: grid points, vertices, rate vertices) handled lazily.
//
// Rounds: solve on the required LMIs plus an initial active set of sampled
// ones (evenly spaced, plus a warm start's active set), check every inactive
// sampled LMI by its least eigenvalue at the returned point, add the most
// violated ones whose cuts are not nearly parallel (cut_selection.h), repeat
// until none is violated. An infeasibility certificate of a subproblem is one
// of the whole problem (the subproblem's multipliers, zero on the inactive
// LMIs); the verdict layer (verdict.h) checks the returned point or
// certificate against the full problem as always.
//
// Two ways to run the rounds, one logic (SeparationOracle):
//  - generic: the layer solves each round's subproblem (LmiProblem::
//    WithLmis) with the inner solver's Solve, the previous round's point as
//    warm start (used by the solvers that take one); a subproblem that ends
//    unbounded below or in a numerical failure (a subset of the LMIs can
//    leave the objective unbounded) is solved again on every LMI;
//  - in the path: an inner solver whose separates_in_path() is true gets the
//    oracle through SolveSeparated and asks it itself, at optima and at
//    centred points of its path, so that it can end a round early and start
//    the next from a point of the last round's path (the Ipopt backend,
//    docs/ipopt_backend.md). It must take the first active set, the checks and
//    the additions from the oracle.
// Measured (docs/ipopt_backend.md, docs/benchmarks.md): the Ipopt backend
// with it by default above 64 sampled LMIs; the CSDP backend without it by
// default (see MakeCsdpSolver).
#ifndef LPV_LMI_CONSTRAINT_GENERATION_H_
#define LPV_LMI_CONSTRAINT_GENERATION_H_

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "lpv/lmi/lmi_problem.h"
#include "lpv/lmi/lmi_solver.h"
#include "lpv/lmi/reduced_problem.h"

namespace lpv {

struct ConstraintGenerationOptions {
  /// Used when the problem has more sampled LMIs than this (0: always when
  /// there are sampled LMIs; negative: never).
  int threshold = 64;
  /// Sampled LMIs in the first active set (evenly spaced) and at most added
  /// per round (the most violated, see max_cosine); at least twice the size
  /// of the largest LMI is used (docs/ipopt_backend.md, "Constraint
  /// generation"). Must be > 0 (InputError).
  int batch = 16;
  /// A round adds the violated LMIs in order of violation but skips each
  /// whose cut (the linearisation of its least eigenvalue at the round's
  /// point) has a normal at a cosine above this with that of an LMI already
  /// added: on a dense grid the most violated LMIs are neighbours with
  /// nearly the same cut. The skipped ones are checked again after the next
  /// round. 1: the `batch` most violated. Measured (docs/ipopt_backend.md):
  /// rate n = 16, N = 1000: 317 -> 66 LMIs active at the end, 745 -> 450
  /// Ipopt iterations; flat between 0.7 and 0.9. Must be in (0, 1]
  /// (InputError).
  double max_cosine = 0.8;
};

/// Throws InputError (source `source`) for a batch <= 0 or a max_cosine
/// outside (0, 1].
void CheckConstraintGenerationOptions(const ConstraintGenerationOptions& o,
                                      const std::string& source);

/// Whether `o` applies constraint generation to `problem` (more sampled LMIs
/// than the threshold, a non-negative threshold).
bool UsesConstraintGeneration(const LmiProblem& problem, const ConstraintGenerationOptions& o);

/// The rounds' state and their one logic: the active set, the check of the
/// inactive sampled LMIs and the choice of those to add. Works in the
/// reduced coordinates z of a ReducedProblem of the same problem (the inner
/// solver's own, or the layer's).
class SeparationOracle {
 public:
  SeparationOracle(const LmiProblem& problem, const ConstraintGenerationOptions& o);

  /// Binds `rp` (ReduceProblem of the problem; it must outlive the oracle's
  /// use) and forms the first active set: every required LMI, the warm
  /// start's active_lmis (options.warm_start), and `batch()` evenly spaced
  /// sampled LMIs. `options.tolerance` sets the violation test.
  void Start(const ReducedProblem& rp, const LmiSolveOptions& options);

  /// The active LMIs, increasing (indices into problem.lmis()).
  const std::vector<int>& active() const { return active_; }
  bool is_active(int b) const { return in_active_[static_cast<std::size_t>(b)] != 0; }
  /// LMIs added per round at most (the option, at least twice the largest LMI).
  int batch() const { return batch_; }
  /// Whether the problem has an objective (on the used scalars).
  bool has_cost() const { return has_cost_; }
  /// Rounds checked so far (calls of Note).
  int rounds() const { return rounds_; }

  /// The inactive sampled LMIs violated at z, (least eigenvalue, index)
  /// pairs, most violated first. Violated: least eigenvalue below minus the
  /// solve tolerance times max(1, |G_b0|_max) on problems with an objective
  /// (an optimum lies on the boundary of the active set's LMIs), below or
  /// at 0 on feasibility problems.
  std::vector<std::pair<double, int>> Violated(const Eigen::VectorXd& z) const;

  /// Adds at most batch() of `violated` (SelectDiverseCuts at z, the
  /// option's max_cosine) to the active set; returns the added ones. The
  /// first is always added, so a non-empty list adds at least one.
  std::vector<int> Add(const std::vector<std::pair<double, int>>& violated,
                       const Eigen::VectorXd& z);

  /// Counts a round and describes it for a log: "round k[ (early check)]:
  /// A active, V violated (least eigenvalue L); ".
  std::string Note(const std::vector<std::pair<double, int>>& violated, bool early);

 private:
  const LmiProblem* problem_;
  ConstraintGenerationOptions o_;
  const ReducedProblem* rp_ = nullptr;
  std::vector<int> sampled_;
  std::vector<int> active_;
  std::vector<char> in_active_;
  int batch_ = 0;
  bool has_cost_ = false;
  double tolerance_ = 0.0;
  int rounds_ = 0;
};

/// Smallest eigenvalue of block b of rp at z.
double BlockMinEigenvalue(const ReducedProblem& rp, int b, const Eigen::VectorXd& z);

/// The layer: an LmiSolver that solves through `inner` with constraint
/// generation when UsesConstraintGeneration(problem, o) (in the inner
/// solver's path when it separates_in_path(), else by rounds of
/// subproblems), and forwards to inner->Solve otherwise. Its name() and
/// available() are the inner solver's. Solve throws InputError for invalid
/// options (CheckConstraintGenerationOptions), before anything else.
std::unique_ptr<LmiSolver> MakeConstraintGenerationSolver(std::unique_ptr<LmiSolver> inner,
                                                          const ConstraintGenerationOptions& o = {});

}  // namespace lpv

#endif  // LPV_LMI_CONSTRAINT_GENERATION_H_
