// Constraint generation over any LmiSolver (constraint_generation.h).
#include "lpv/lmi/constraint_generation.h"

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "lpv/core/error.h"
#include "lpv/lmi/cut_selection.h"

namespace lpv {

void CheckConstraintGenerationOptions(const ConstraintGenerationOptions& o,
                                      const std::string& source) {
  if (o.batch <= 0) {
    ThrowInputError(source, "constraint_generation.batch", "must be positive",
                    std::to_string(o.batch));
  }
  if (!(o.max_cosine > 0.0 && o.max_cosine <= 1.0)) {
    ThrowInputError(source, "constraint_generation.max_cosine", "must be in (0, 1]",
                    FormatNumber(o.max_cosine));
  }
}

bool UsesConstraintGeneration(const LmiProblem& problem, const ConstraintGenerationOptions& o) {
  if (o.threshold < 0) return false;
  int sampled = 0;
  for (const LmiConstraint& c : problem.lmis()) sampled += c.role == LmiRole::kSampled ? 1 : 0;
  return sampled > o.threshold;
}

double BlockMinEigenvalue(const ReducedProblem& rp, int b, const Eigen::VectorXd& z) {
  const Eigen::MatrixXd G = rp.BlockValue(b, z);
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(G, Eigen::EigenvaluesOnly);
  return eig.eigenvalues()(0);
}

SeparationOracle::SeparationOracle(const LmiProblem& problem,
                                   const ConstraintGenerationOptions& o)
    : problem_(&problem), o_(o) {}

void SeparationOracle::Start(const ReducedProblem& rp, const LmiSolveOptions& options) {
  rp_ = &rp;
  tolerance_ = options.tolerance;
  rounds_ = 0;
  has_cost_ = false;
  for (int j = 0; j < rp.num_reduced; ++j) {
    has_cost_ = has_cost_ || (rp.used[static_cast<std::size_t>(j)] && rp.cost(j) != 0.0);
  }
  const std::vector<LmiConstraint>& lmis = problem_->lmis();
  sampled_.clear();
  in_active_.assign(lmis.size(), 0);
  for (int b = 0; b < static_cast<int>(lmis.size()); ++b) {
    if (lmis[static_cast<std::size_t>(b)].role == LmiRole::kSampled) {
      sampled_.push_back(b);
    } else {
      in_active_[static_cast<std::size_t>(b)] = 1;
    }
  }
  batch_ = o_.batch;
  for (const ReducedBlock& rb : rp.blocks) {
    batch_ = std::max(batch_, 2 * static_cast<int>(rb.constant.rows()));
  }
  if (options.warm_start != nullptr) {
    for (int b : options.warm_start->active_lmis) {
      if (b >= 0 && b < static_cast<int>(in_active_.size())) in_active_[static_cast<std::size_t>(b)] = 1;
    }
  }
  // Evenly spaced sampled LMIs.
  const int ns = static_cast<int>(sampled_.size());
  const int first = std::min(batch_, ns);
  for (int i = 0; i < first; ++i) {
    in_active_[static_cast<std::size_t>(
        sampled_[static_cast<std::size_t>((static_cast<long long>(i) * ns) / first)])] = 1;
  }
  active_.clear();
  for (int b = 0; b < static_cast<int>(in_active_.size()); ++b) {
    if (in_active_[static_cast<std::size_t>(b)]) active_.push_back(b);
  }
}

std::vector<std::pair<double, int>> SeparationOracle::Violated(const Eigen::VectorXd& z) const {
  std::vector<std::pair<double, int>> v;
  for (int b : sampled_) {
    if (in_active_[static_cast<std::size_t>(b)]) continue;
    const ReducedBlock& rb = rp_->blocks[static_cast<std::size_t>(b)];
    const double lam = BlockMinEigenvalue(*rp_, b, z);
    const double tol_b =
        (has_cost_ ? tolerance_ : 0.0) * std::max(1.0, rb.constant.cwiseAbs().maxCoeff());
    if (!(lam > (has_cost_ ? -tol_b : 0.0))) v.emplace_back(lam, b);
  }
  std::sort(v.begin(), v.end());
  return v;
}

std::vector<int> SeparationOracle::Add(const std::vector<std::pair<double, int>>& violated,
                                       const Eigen::VectorXd& z) {
  const std::vector<int> added = SelectDiverseCuts(*rp_, violated, z, batch_, o_.max_cosine);
  for (int b : added) {
    in_active_[static_cast<std::size_t>(b)] = 1;
    active_.push_back(b);
  }
  std::sort(active_.begin(), active_.end());
  return added;
}

std::string SeparationOracle::Note(const std::vector<std::pair<double, int>>& violated,
                                   bool early) {
  ++rounds_;
  return "round " + std::to_string(rounds_) + (early ? " (early check)" : "") + ": " +
         std::to_string(active_.size()) + " active, " + std::to_string(violated.size()) +
         " violated" +
         (violated.empty() ? std::string()
                           : " (least eigenvalue " + FormatNumber(violated[0].first) + ")") +
         "; ";
}

namespace {

using Clock = std::chrono::steady_clock;

/// The layer (MakeConstraintGenerationSolver).
class ConstraintGenerationSolver final : public LmiSolver {
 public:
  ConstraintGenerationSolver(std::unique_ptr<LmiSolver> inner, ConstraintGenerationOptions o)
      : inner_(std::move(inner)), o_(o) {}
  std::string name() const override { return inner_->name(); }
  bool available() const override { return inner_->available(); }
  LmiSolution Solve(const LmiProblem& problem, const LmiSolveOptions& options) override {
    CheckConstraintGenerationOptions(o_, "constraint generation options");
    if (!UsesConstraintGeneration(problem, o_)) return inner_->Solve(problem, options);
    SeparationOracle oracle(problem, o_);
    if (inner_->separates_in_path()) return inner_->SolveSeparated(problem, options, oracle);
    return SolveByRounds(problem, options, oracle);
  }

 private:
  LmiSolution SolveByRounds(const LmiProblem& problem, const LmiSolveOptions& options,
                            SeparationOracle& oracle);

  std::unique_ptr<LmiSolver> inner_;
  ConstraintGenerationOptions o_;
};

/// z with x = rp.x0 + rp.T z (T orthonormal; T = I when empty).
Eigen::VectorXd ReducedPoint(const ReducedProblem& rp, const Eigen::VectorXd& x) {
  const Eigen::VectorXd dx = x - rp.x0;
  return rp.T.size() == 0 ? dx : Eigen::VectorXd(rp.T.transpose() * dx);
}

/// Multipliers of the active LMIs (`duals`, in the order of `active`) as
/// multipliers of every LMI of `problem`, zero on the inactive ones; empty
/// when `duals` does not match `active`.
std::vector<Eigen::MatrixXd> PaddedDuals(const LmiProblem& problem, const std::vector<int>& active,
                                         const std::vector<Eigen::MatrixXd>& duals) {
  std::vector<Eigen::MatrixXd> full;
  if (duals.size() != active.size()) return full;
  full.reserve(problem.lmis().size());
  for (const LmiConstraint& c : problem.lmis()) {
    const Eigen::Index m = c.F.rows();
    full.push_back(Eigen::MatrixXd::Zero(m, m));
  }
  for (std::size_t k = 0; k < active.size(); ++k) {
    full[static_cast<std::size_t>(active[k])] = duals[k];
  }
  return full;
}

LmiSolution ConstraintGenerationSolver::SolveByRounds(const LmiProblem& problem,
                                                      const LmiSolveOptions& options,
                                                      SeparationOracle& oracle) {
  CheckSolveOptions(options, "constraint generation options");
  const Clock::time_point start = Clock::now();
  const auto elapsed = [&start] {
    return std::chrono::duration<double>(Clock::now() - start).count();
  };
  // The layer's own reduced form, for the checks only (every round's solve
  // reduces its subproblem itself).
  const ReducedProblem rp = ReduceProblem(problem);
  if (!rp.equalities_consistent) return inner_->Solve(problem, options);
  oracle.Start(rp, options);
  // The caller's start for the first round (its active set is the oracle's
  // first), each round's point for the next.
  LmiSolution warm;
  const LmiSolution* warm_start = nullptr;
  if (options.warm_start != nullptr) {
    warm.x = options.warm_start->x;
    warm_start = &warm;
  }
  std::string log = "constraint generation: ";
  int iterations = 0;
  int subproblems = 0;
  LmiSolution sub;
  for (;;) {
    LmiSolveOptions round = options;
    round.warm_start = warm_start;
    round.max_iterations = std::max(1, options.max_iterations - iterations);
    if (std::isfinite(options.time_limit_seconds)) {
      round.time_limit_seconds = std::max(1e-3, options.time_limit_seconds - elapsed());
    }
    sub = inner_->Solve(problem.WithLmis(oracle.active()), round);
    iterations += sub.iterations;
    subproblems += std::max(1, sub.subproblems);
    if (sub.status == SolverStatus::kDualInfeasible ||
        sub.status == SolverStatus::kNumericalFailure) {
      // Unbounded below on a subset of the LMIs says nothing of the whole,
      // and a subset can leave the objective unbounded where the whole
      // problem is not: an interior-point solver then often ends without
      // accuracy rather than with a certificate (CSDP on the first active
      // set of synthesis n = 8, N = 100: code 3, "full accuracy not
      // achieved"). Solved again on every LMI.
      log += "round " + std::to_string(oracle.rounds() + 1) + ": " +
             std::to_string(oracle.active().size()) + " active, " +
             SolverStatusName(sub.status) + " (" + sub.raw_status + "): again on every LMI; ";
      round.warm_start = nullptr;
      round.max_iterations = std::max(1, options.max_iterations - iterations);
      if (std::isfinite(options.time_limit_seconds)) {
        round.time_limit_seconds = std::max(1e-3, options.time_limit_seconds - elapsed());
      }
      LmiSolution all = inner_->Solve(problem, round);
      all.iterations += iterations;
      all.subproblems += subproblems;
      all.raw_status = log + "last solve: " + all.raw_status;
      all.seconds = elapsed();
      return all;
    }
    // A certificate of the subproblem is one of the whole (PaddedDuals); any
    // other outcome but an optimum is the answer as it is.
    if (sub.status != SolverStatus::kSolved) break;
    const Eigen::VectorXd z = ReducedPoint(rp, sub.x);
    const std::vector<std::pair<double, int>> violated = oracle.Violated(z);
    log += oracle.Note(violated, false);
    if (violated.empty()) break;
    if (iterations >= options.max_iterations) {
      sub.status = SolverStatus::kIterationLimit;
      break;
    }
    if (std::isfinite(options.time_limit_seconds) && elapsed() >= options.time_limit_seconds) {
      sub.status = SolverStatus::kTimeLimit;
      break;
    }
    oracle.Add(violated, z);
    warm.x = sub.x;
    warm_start = &warm;
  }
  LmiSolution sol = std::move(sub);
  sol.lmi_duals = PaddedDuals(problem, oracle.active(), sol.lmi_duals);
  if (sol.lmi_duals.empty()) sol.equality_duals.resize(0);
  sol.active_lmis = oracle.active();
  sol.iterations = iterations;
  sol.subproblems = subproblems;
  sol.raw_status = log + "last round: " + sol.raw_status;
  sol.seconds = elapsed();
  return sol;
}

}  // namespace

std::unique_ptr<LmiSolver> MakeConstraintGenerationSolver(std::unique_ptr<LmiSolver> inner,
                                                          const ConstraintGenerationOptions& o) {
  return std::make_unique<ConstraintGenerationSolver>(std::move(inner), o);
}

}  // namespace lpv
