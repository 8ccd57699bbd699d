// The Ipopt backend of LmiSolver: phases, formulations, constraint
// generation, status mapping and the process-wide lock (see
// lpv/lmi/ipopt_solver.h and docs/ipopt_backend.md).
#include "lpv/lmi/ipopt_solver.h"

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpUtils.hpp>

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <cmath>
#include <functional>
#include <limits>
#include <mutex>
#include <numeric>
#include <string>
#include <utility>
#include <vector>

#include "lpv/core/error.h"
#include "lpv/lmi/certificate_polish.h"
#include "lpv/lmi/reduced_problem.h"
#include "solvers/ipopt/cut_selection.h"
#include "solvers/ipopt/dense_ma27.h"
#include "solvers/ipopt/epigraph_split.h"
#include "solvers/ipopt/interior_step.h"
#include "solvers/ipopt/lmi_nlp.h"
#include "solvers/ipopt/scaled_stage.h"

namespace lpv {
namespace {

using ipopt_internal::EpigraphShift;
using ipopt_internal::EpigraphSplit;
using ipopt_internal::InstallDenseMa27;
using ipopt_internal::SelectDiverseCuts;
using ipopt_internal::StepInside;
using ipopt_internal::SplitEpigraph;
using ipopt_internal::LmiNlp;
using ipopt_internal::NlpResult;
using ipopt_internal::NlpSetup;
using ipopt_internal::BarrierPoint;
using ipopt_internal::PathShape;
using ipopt_internal::ScaledStage;
using ipopt_internal::StageEnd;
using ipopt_internal::StageNlp;
using ipopt_internal::StageResult;
using ipopt_internal::StageSetup;
using Clock = std::chrono::steady_clock;

/// Ipopt 3.11 with MUMPS keeps global state: one solve at a time per process.
std::mutex& IpoptMutex() {
  static std::mutex mutex;
  return mutex;
}

const char* IpoptStatusText(int status) {
  switch (status) {
    case Ipopt::Solve_Succeeded: return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level: return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected: return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small: return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates: return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop: return "User_Requested_Stop";
    case Ipopt::Feasible_Point_Found: return "Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded: return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed: return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation: return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded: return "Maximum_CpuTime_Exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom: return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition: return "Invalid_Problem_Definition";
    case Ipopt::Invalid_Option: return "Invalid_Option";
    case Ipopt::Invalid_Number_Detected: return "Invalid_Number_Detected";
    case Ipopt::Unrecoverable_Exception: return "Unrecoverable_Exception";
    case Ipopt::NonIpopt_Exception_Thrown: return "NonIpopt_Exception_Thrown";
    case Ipopt::Insufficient_Memory: return "Insufficient_Memory";
    case Ipopt::Internal_Error: return "Internal_Error";
    default: return "unknown Ipopt status";
  }
}

/// Every Ipopt application status mapped to the library's status. The NLPs
/// posed here are always feasible (phase 1) or start strictly feasible
/// (phase 2), so Ipopt's "infeasible" and restoration failures are numerical
/// failures, never statements about the LMI; diverging iterates (possible
/// only in the pivot formulation's phase 2, which has no box) mean the
/// objective is unbounded below.
SolverStatus MapIpoptStatus(int status) {
  switch (status) {
    case Ipopt::Solve_Succeeded:
    case Ipopt::Solved_To_Acceptable_Level:
      return SolverStatus::kSolved;
    case Ipopt::Diverging_Iterates:
      return SolverStatus::kDualInfeasible;
    case Ipopt::Maximum_Iterations_Exceeded:
      return SolverStatus::kIterationLimit;
    case Ipopt::Maximum_CpuTime_Exceeded:
      return SolverStatus::kTimeLimit;
    case Ipopt::Not_Enough_Degrees_Of_Freedom:
    case Ipopt::Invalid_Problem_Definition:
    case Ipopt::Invalid_Option:
      return SolverStatus::kInvalidProblem;
    case Ipopt::Infeasible_Problem_Detected:
    case Ipopt::Search_Direction_Becomes_Too_Small:
    case Ipopt::User_Requested_Stop:
    case Ipopt::Feasible_Point_Found:
    case Ipopt::Restoration_Failed:
    case Ipopt::Error_In_Step_Computation:
    case Ipopt::Invalid_Number_Detected:
    case Ipopt::Unrecoverable_Exception:
    case Ipopt::NonIpopt_Exception_Thrown:
    case Ipopt::Insufficient_Memory:
    case Ipopt::Internal_Error:
    default:
      return SolverStatus::kNumericalFailure;
  }
}

/// What one Ipopt call returned.
struct CallOutcome {
  int app_status = Ipopt::Internal_Error;
  int iterations = 0;
  NlpResult result;
};

/// Bookkeeping of one LmiSolver::Solve.
struct SolveContext {
  const ReducedProblem* reduced = nullptr;
  const LmiSolveOptions* options = nullptr;
  Clock::time_point deadline = Clock::time_point::max();
  int iterations = 0;
  int calls = 0;
  std::string log;  // raw status trail
  /// One application per Solve, initialised once: creating and
  /// initialising one per Ipopt call (option registry, journals) was a
  /// visible part of the time of small solves.
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app;
  /// Constraint generation's early check (IpoptBackendOptions::
  /// constraint_generation_early_gap): called with the reduced z of every
  /// centred phase-2 point whose relative gap is at most early_gap; true
  /// (some inactive LMI violated there) ends the path at that point with
  /// `interrupted` set. Empty: no check.
  std::function<bool(const Eigen::VectorXd&)> early_check;
  double early_gap = 0.0;
  bool interrupted = false;  ///< the last phase-2 path ended by the check
  IpoptLinearSolver linear_solver = IpoptLinearSolver::kAuto;
  int dense_calls = 0;            ///< Ipopt calls run with the dense LDL'
  long dense_factorizations = 0;  ///< factorisations it did in them
};

/// Whether an Ipopt call on `nlp` uses the dense LDL' (IpoptLinearSolver).
bool UseDenseSolver(IpoptLinearSolver choice, Ipopt::TNLP& nlp) {
  if (choice != IpoptLinearSolver::kAuto) return choice == IpoptLinearSolver::kDense;
  Ipopt::Index n = 0, m = 0, nnz_jac = 0, nnz_h = 0;
  Ipopt::TNLP::IndexStyleEnum style = Ipopt::TNLP::C_STYLE;
  if (!nlp.get_nlp_info(n, m, nnz_jac, nnz_h, style)) return false;
  // Ipopt's augmented system: x, the inequalities' slacks and both
  // multiplier blocks, at most n + 2m rows; its lower triangle holds the
  // Hessian, the Jacobians and the diagonals.
  const double rows = static_cast<double>(n) + 2.0 * static_cast<double>(m);
  if (rows > kDenseKktLimit) return false;
  const double entries = static_cast<double>(nnz_h) + 2.0 * static_cast<double>(nnz_jac) + rows;
  return entries >= 0.05 * rows * (rows + 1.0) / 2.0;
}

/// Ipopt's own tolerance in a barrier stage: a fallback, the stage normally
/// ends by the Newton-decrement test (kDecrementStop). In the scaled
/// coordinates the gradient is of the size of the decrement, so 1e-6 is far
/// inside the decrement test; the duality gap, not this, sets the accuracy.
constexpr double kCenteringTolerance = 1e-6;

/// A barrier subproblem is centred enough once the Newton decrement of
/// f / mu is at most this: the Newton-corrected duals are then positive
/// semidefinite (decrement < 1), so the duality gap is known exactly, and
/// the decrement, unlike Ipopt's gradient test, is affine invariant: it does
/// not stall at the gradient's roundoff floor when cond(G) is large.
/// 0.5, not 0.25: fewer Newton steps per stage with the same final gap
/// (measured on nine benchmark cases, n = 2..12: 362 -> 323 Ipopt
/// iterations; docs/ipopt_backend.md).
constexpr double kDecrementStop = 0.5;

/// Phase 1's path starts at this mu. Measured and not adopted: starting at
/// 0.01 saves the first stage's centring (7-18 Ipopt iterations; nine
/// benchmark cases n = 2..12: 323 -> 220 iterations in all, 0.1: 224), but
/// on weakly infeasible problems (sup t = 0, e.g. the bounded real lemma of
/// an unstable A, tests/analysis/l2_gain_test.cc) the path then ends where
/// the box multipliers leave the infeasibility certificate's radius below
/// 1e6 (6.7e4 instead of 1.8e6): `unknown` instead of `infeasible`.
constexpr double kPhase1Mu = 1.0;

/// A barrier stage ended well: Ipopt converged, or the centring stop hit.
bool StageOk(int app_status, const StageResult& r) {
  return MapIpoptStatus(app_status) == SolverStatus::kSolved ||
         (app_status == Ipopt::User_Requested_Stop && r.centred);
}

/// A barrier stage after a centred one ended without centring (Newton
/// decrement >= 1 or not computable): Ipopt's steps lost accuracy (the KKT
/// matrix is the Hessian, whose condition is cond(G)^2). The path stops
/// there and keeps the previous point, whose gap is known.
bool Stalled(const StageResult& r, const StageResult& previous) {
  return std::isfinite(previous.gap) && !(r.decrement < 1.0) && !r.early_stop && !r.deadline_hit;
}

/// The barrier path is done: the duality gap (ProblemGap) is below tol
/// relative.
bool PathDone(double gap, double tol, double objective) {
  return gap <= tol * (1.0 + std::abs(objective));
}

/// A bound on the duality gap of the LMI problem over the box (not of the
/// boxed barrier problem) at a stage's end. The blocks' duals alone satisfy
/// the dual equations up to r = u_lo - u_hi (the box multipliers), so for
/// every feasible z* in the box c'z* >= -<F_0, Z> - r'z* >= -<F_0, Z> -
/// box |r|_1, and c'z - that <= sum <G_b, Z_b> - r'z + box |r|_1. With the
/// box inactive the last two terms are about 2 mu sum |z_j| / box, far below
/// the box's own share mu * 2 n of the barrier problem's gap (a stage).
double ProblemGap(const PathShape& shape, const StageResult& r, const BarrierPoint& p) {
  if (!(shape.box < 1e19) || p.box_lower.size() == 0) return r.gap;
  const Eigen::VectorXd res = p.box_lower - p.box_upper;
  const Eigen::Index nv = res.size();
  return r.gap - r.gap_scalars - res.dot(p.u.head(nv)) + shape.box * res.cwiseAbs().sum();
}



/// The mu for which the stage's start w = 0 is most centred: in the scaled
/// coordinates the Hessian there is I, so the Newton decrement of
/// c'w / mu - log det is |c / mu + b| with b the barrier's gradient at 0
/// (b_j = -sum_b tr Q_bj - sum_i Qs_ij), least at 1 / mu = -c'b / c'c.
/// Phase 2 starts here, at phase 1's point or, after a constraint-generation
/// round, at a point of the previous round's path. `fallback` when c'b >= 0.
double MostCentredMu(const ScaledStage& stage, double fallback) {
  const StageSetup& s = stage.setup();
  Eigen::VectorXd b = Eigen::VectorXd::Zero(s.n);
  for (const ipopt_internal::StageBlock& blk : s.blocks) {
    for (Eigen::Index i = 0; i < blk.m; ++i) {
      b -= blk.Q.row(SvecDiagonal(i, blk.m)).transpose();
    }
  }
  if (s.Qs.rows() > 0) b -= s.Qs.colwise().sum().transpose();
  const double cb = s.cost.dot(b);
  const double cc = s.cost.squaredNorm();
  if (!(cb < 0.0) || !(cc > 0.0)) return fallback;
  const double mu = -cc / cb;
  return std::isfinite(mu) && mu > 0.0 ? mu : fallback;
}

/// Predictor after a centred stage (mu_prev): the central path's tangent in
/// the stage's scaled coordinates is dw/dmu = c / mu^2, so going to
/// (1 - a) mu_prev moves by a d, d = -c / mu_prev; a is 0.95 of the way to
/// the boundary (at most 0.99) and the next mu is mu_prev (1 - a)^3, at
/// least 1e-3 mu_prev (Mehrotra's cube). Measured on nine common/rate cases
/// (n = 4..16): 688 -> 574 Ipopt iterations; common n = 12, N = 100: 461 ->
/// 295; against the earlier rule (mu x 0.02 after a stage of <= 8 Ipopt
/// iterations, x 0.1 after <= 20, else x 0.3, from w = 0). Returns the
/// start w and sets *mu.
Eigen::VectorXd Predict(const ScaledStage& stage, double mu_prev, double* mu) {
  const Eigen::VectorXd d = -stage.setup().cost / mu_prev;
  const double a = std::min(0.99, 0.95 * stage.MaxStep(d));
  *mu = mu_prev * std::max(std::pow(1.0 - a, 3.0), 1e-3);
  return a * d;
}

/// The start of a barrier path: u = (z_vars, t), G_b(z) - t I.
BarrierPoint StartPoint(const PathShape& shape, const Eigen::VectorXd& z, double t) {
  BarrierPoint p;
  const Eigen::Index nv = static_cast<Eigen::Index>(shape.vars.size());
  p.u.resize(nv + (shape.with_t ? 1 : 0));
  for (Eigen::Index i = 0; i < nv; ++i) p.u(i) = z(shape.vars[static_cast<std::size_t>(i)]);
  if (shape.with_t) p.u(nv) = t;
  for (int b : shape.blocks) {
    Eigen::MatrixXd G = shape.reduced->BlockValue(b, z);
    if (shape.with_t) G.diagonal().array() -= t;
    p.G.push_back(std::move(G));
  }
  return p;
}

/// Runs Ipopt on `nlp` with tolerance tol within the solve's iteration
/// budget (and at most `cap` iterations); the Ipopt status, and the
/// iterations in *iterations.
int OptimizeTnlp(const Ipopt::SmartPtr<Ipopt::TNLP>& nlp, double tol, SolveContext& ctx,
                 int* iterations, int cap = std::numeric_limits<int>::max()) {
  *iterations = 0;
  if (Ipopt::IsNull(ctx.app)) {
    ctx.app = IpoptApplicationFactory();
    Ipopt::OptionsList& o = *ctx.app->Options();
    o.SetStringValue("sb", "yes");
    o.SetIntegerValue("print_level", ctx.options->verbose ? 5 : 0);
    o.SetIntegerValue("acceptable_iter", 3);
    o.SetStringValue("mu_strategy", "adaptive");
    o.SetStringValue("hessian_approximation", "exact");
    // MUMPS reserves mumps_mem_percent extra workspace (default 1000%) at
    // every factorisation set-up; on these small dense KKT systems the page
    // faults of that allocation dominated the time of a solve (perf). Ipopt
    // enlarges it and refactors if MUMPS reports too little.
    o.SetIntegerValue("mumps_mem_percent", 20);
    // "": no options file (an ipopt.opt in the working directory must not
    // change what the library computes).
    if (ctx.app->Initialize("") != Ipopt::Solve_Succeeded) {
      ctx.app = nullptr;
      return Ipopt::Invalid_Option;
    }
  }
  Ipopt::OptionsList& o = *ctx.app->Options();
  const bool dense = UseDenseSolver(ctx.linear_solver, *nlp);
  if (dense) {
    InstallDenseMa27();
    o.SetStringValue("linear_solver", "ma27");
    // No MC19 scaling (the MUMPS runs use none either), and the workspace
    // the dense factor needs, no more (Ipopt's default reserves 5x).
    o.SetStringValue("linear_system_scaling", "none");
    o.SetNumericValue("ma27_la_init_factor", 1.0);
    o.SetNumericValue("ma27_liw_init_factor", 1.0);
  } else {
    o.SetStringValue("linear_solver", "mumps");
  }
  const long factorizations_before = lpv_dense_ma27_factorizations();
  o.SetNumericValue("tol", tol);
  o.SetNumericValue("acceptable_tol", std::max(100.0 * tol, 1e-6));
  const int remaining = std::max(1, std::min(cap, ctx.options->max_iterations - ctx.iterations));
  o.SetIntegerValue("max_iter", remaining);
  const int status = static_cast<int>(ctx.app->OptimizeTNLP(nlp));
  if (Ipopt::IsValid(ctx.app->Statistics())) {
    *iterations = ctx.app->Statistics()->IterationCount();
  }
  ctx.iterations += *iterations;
  ++ctx.calls;
  // Solves are serialised (IpoptMutex), so the difference is this call's.
  ctx.dense_factorizations += lpv_dense_ma27_factorizations() - factorizations_before;
  if (dense) ++ctx.dense_calls;
  return status;
}

CallOutcome RunIpopt(NlpSetup setup, double tol, SolveContext& ctx) {
  CallOutcome out;
  setup.deadline = ctx.deadline;
  Ipopt::SmartPtr<LmiNlp> nlp = new LmiNlp(std::move(setup));
  out.app_status = OptimizeTnlp(Ipopt::SmartPtr<Ipopt::TNLP>(nlp), tol, ctx, &out.iterations);
  out.result = nlp->result();
  return out;
}

/// Smallest eigenvalue of every block in `blocks` at z.
double MinEigenvalue(const ReducedProblem& rp, int b, const Eigen::VectorXd& z) {
  const Eigen::MatrixXd G = rp.BlockValue(b, z);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(G, Eigen::EigenvaluesOnly);
  return eig.eigenvalues()(0);
}

/// The least eigenvalue of the blocks `blocks` at z (+inf when there are none).
double LeastEigenvalue(const ReducedProblem& rp, const std::vector<int>& blocks,
                       const Eigen::VectorXd& z) {
  double lam = std::numeric_limits<double>::infinity();
  for (int b : blocks) lam = std::min(lam, MinEigenvalue(rp, b, z));
  return lam;
}

/// z clamped to 0.9 of the box |z_j| <= bound (phase 1's barrier needs a
/// positive slack to it).
Eigen::VectorXd InsideBox(const Eigen::VectorXd& z, double bound) {
  return z.cwiseMax(-0.9 * bound).cwiseMin(0.9 * bound);
}

/// sum of m_b over `blocks` (the barrier's duality-gap bound is mu times it).
double SumOfBlockSizes(const ReducedProblem& rp, const std::vector<int>& blocks) {
  double total = 0.0;
  for (int b : blocks) total += static_cast<double>(rp.blocks[static_cast<std::size_t>(b)].constant.rows());
  return total;
}

/// Outcome of solving on one set of blocks.
struct SubResult {
  SolverStatus status = SolverStatus::kNotSet;
  Eigen::VectorXd z;
  std::vector<Eigen::MatrixXd> duals;
  double objective = std::numeric_limits<double>::quiet_NaN();
  bool phase1_infeasible = false;
};

/// A centred point of a phase-2 path: its mu and the reduced z.
struct TrailPoint {
  double mu = 0.0;
  Eigen::VectorXd z;
};

/// Where a barrier path ended.
struct PathEnd {
  BarrierPoint point;     ///< the last accepted point (the start if none)
  StageResult last;       ///< the last accepted stage's result
  int status = Ipopt::Internal_Error;  ///< Solve_Succeeded when converged
  bool accepted = false;  ///< some stage was accepted
};

/// The barrier path over `shape` from `start`: stages in coordinates scaled
/// at each stage's base point (scaled_stage.h), mu from mu0 down by Predict,
/// until the duality gap is below tol (PathDone), phase 1 stops early
/// (t >= stop_t, or t + gap < 0), the path stalls, Ipopt fails, or the
/// deadline passes.
PathEnd BarrierPath(const PathShape& shape, const BarrierPoint& start, double mu0,
                    double stop_t, SolveContext& ctx,
                    int stage_cap = std::numeric_limits<int>::max(),
                    std::vector<TrailPoint>* trail = nullptr,
                    const Eigen::VectorXd* z_template = nullptr) {
  const ReducedProblem& rp = *shape.reduced;
  const double tol = ctx.options->tolerance;
  const double total = SumOfBlockSizes(rp, shape.blocks);
  const Eigen::Index nu = start.u.size();
  PathEnd end;
  end.point = start;
  ctx.interrupted = false;  // set below only by this path's early check
  double mu_prev = 0.0;  // mu of the last centred stage (0: none)
  ScaledStage prev_stage;
  StageEnd prev_end;
  for (double mu = mu0;;) {
    // From the previous stage's end when it allows (ScaledStage::Rebase:
    // no QR; rate n = 16, N = 2: Build was 30 % of the time), else from the
    // original data.
    ScaledStage stage;
    const bool rebased = prev_end.valid && stage.Rebase(prev_stage, prev_end);
    if (!rebased && !stage.Build(shape, end.point)) {
      end.status = Ipopt::Error_In_Step_Computation;
      ctx.log += "scaled stage not built at mu = " + FormatNumber(mu) + "; ";
      break;
    }
    if (mu < 0.0) mu = MostCentredMu(stage, -mu);
    const Eigen::VectorXd w0 =
        mu_prev > 0.0 ? Predict(stage, mu_prev, &mu) : Eigen::VectorXd::Zero(nu);
    stage.ScaleCost(1.0 / mu);
    StageSetup& setup = stage.mutable_setup();
    setup.w_start = w0;
    setup.decrement_stop = kDecrementStop;
    setup.deadline = ctx.deadline;
    if (shape.with_t) {
      // t = t_k + e_t' R^{-1} w: the last row of R^{-1}, R^{-T} e_t.
      Eigen::VectorXd e = Eigen::VectorXd::Zero(nu);
      e(nu - 1) = 1.0;
      setup.t_direction = stage.StepTranspose(e);
      setup.t_offset = end.point.u(nu - 1);
      setup.stop_t = stop_t;
    }
    Ipopt::SmartPtr<StageNlp> nlp = new StageNlp(setup);
    int iterations = 0;
    const int app_status = OptimizeTnlp(Ipopt::SmartPtr<Ipopt::TNLP>(nlp), kCenteringTolerance,
                                        ctx, &iterations, stage_cap);
    StageResult r = nlp->result();
    StageEnd stage_end;
    nlp->TakeEnd(&stage_end);
    end.status = app_status;
    if (!r.have_final) break;
    // Back to the units of c'w - mu log det.
    r.gap *= mu;
    r.gap_scalars *= mu;
    for (Eigen::MatrixXd& Z : r.Z) Z *= mu;
    r.zs *= mu;
    if (ctx.options->verbose) {
      std::printf("lpv ipopt stage (%s): mu %.3e, %d iterations, %s%s, decrement %.3e, gap %.3e\n",
                  rebased ? "rebased" : "built", mu, iterations, IpoptStatusText(app_status),
                  r.centred ? " (centred)" : "", r.decrement, r.gap);
    }
    if (end.accepted && Stalled(r, end.last)) {
      end.status = Ipopt::Search_Direction_Becomes_Too_Small;
      ctx.log += "barrier path stalled at mu = " + FormatNumber(mu) + " (last gap " +
                 FormatNumber(end.last.gap) + "); ";
      break;
    }
    end.point = stage.Advance(end.point, r.w, r.Z, r.zs);
    prev_stage = std::move(stage);
    prev_end = std::move(stage_end);
    if (!r.duals_exact) {
      // mu G^{-1} does not satisfy the dual equations: the next stage's cost
      // must not be taken from it.
      end.point.Z.clear();
      end.point.box_lower.resize(0);
      end.point.box_upper.resize(0);
    }
    end.last = r;
    end.accepted = true;
    if (r.early_stop || r.deadline_hit || !StageOk(app_status, r)) break;
    end.status = Ipopt::Solve_Succeeded;
    mu_prev = mu;
    // The reduced z of the current point (the path's scalars set in the template).
    const auto reduced_z = [&] {
      Eigen::VectorXd z = *z_template;
      for (std::size_t i = 0; i < shape.vars.size(); ++i) {
        z(shape.vars[i]) = end.point.u(static_cast<Eigen::Index>(i));
      }
      return z;
    };
    if (trail != nullptr && r.centred && z_template != nullptr) {
      trail->push_back(TrailPoint{mu, reduced_z()});
    }
    double objective = shape.cost.dot(end.point.u);
    const double gap = ProblemGap(shape, r, end.point);
    if (shape.with_t) {
      // max t <= t + gap: once that is negative the corrected duals are
      // already an infeasibility certificate (verified by lpv/lmi/verdict.h).
      if (end.point.u(nu - 1) + gap < 0.0) break;
      objective = end.point.u(nu - 1);
    }
    if (PathDone(gap, tol, objective)) break;
    if (!shape.with_t && r.centred && ctx.early_check && z_template != nullptr &&
        gap <= ctx.early_gap * (1.0 + std::abs(objective))) {
      if (ctx.early_check(reduced_z())) {
        ctx.interrupted = true;
        break;
      }
    }
    if (!std::isfinite(gap) && mu * total < 1e-3 * tol * (1.0 + std::abs(objective))) {
      // mu is far below where the gap should have closed, and it is still
      // unknown (the stages end with decrement >= 1): no optimum to claim.
      end.status = Ipopt::Search_Direction_Becomes_Too_Small;
      ctx.log += "barrier path exhausted at mu = " + FormatNumber(mu) + " without a known gap; ";
      break;
    }
  }
  return end;
}

/// The path's end as reduced z, duals in problem order, t.
void PathResultInto(const PathShape& shape, const PathEnd& end, const Eigen::VectorXd& z_start,
                    NlpResult* r) {
  *r = NlpResult();
  r->have_final = true;
  r->early_stop = end.last.early_stop;
  r->deadline_hit = end.last.deadline_hit;
  r->z = z_start;
  const Eigen::Index nv = static_cast<Eigen::Index>(shape.vars.size());
  for (Eigen::Index i = 0; i < nv; ++i) r->z(shape.vars[static_cast<std::size_t>(i)]) = end.point.u(i);
  r->t = shape.with_t ? end.point.u(nv) : 0.0;
  const ReducedProblem& rp = *shape.reduced;
  r->duals.assign(rp.blocks.size(), Eigen::MatrixXd());
  for (std::size_t b = 0; b < rp.blocks.size(); ++b) {
    const Eigen::Index m = rp.blocks[b].constant.rows();
    r->duals[b] = Eigen::MatrixXd::Zero(m, m);
  }
  if (end.point.Z.size() == shape.blocks.size()) {
    for (std::size_t bi = 0; bi < shape.blocks.size(); ++bi) {
      r->duals[static_cast<std::size_t>(shape.blocks[bi])] = end.point.Z[bi];
    }
  }
}

class IpoptSolver final : public LmiSolver {
 public:
  explicit IpoptSolver(IpoptBackendOptions o) : o_(o) {}
  std::string name() const override {
    return std::string("ipopt-") + IpoptFormulationName(o_.formulation);
  }
  bool available() const override { return true; }
  LmiSolution Solve(const LmiProblem& problem, const LmiSolveOptions& options) override;

 private:
  SubResult SolveBlocks(const std::vector<int>& vars, const std::vector<int>& blocks,
                        const Eigen::VectorXd& z0, bool has_cost, SolveContext& ctx,
                        std::vector<TrailPoint>* trail = nullptr) const;
  SubResult Phase1(const std::vector<int>& vars, const std::vector<int>& blocks,
                   const Eigen::VectorXd& z0, double stop_t, SolveContext& ctx,
                   double* t_out) const;
  /// Phase 1 on the blocks without epigraph scalars (epigraph_split.h),
  /// then the scalars shifted so that their blocks are inside by the kept
  /// blocks' margin: true with the result in *p1 and its least eigenvalue
  /// in *t1 (a failure or certificate of the kept blocks included; when the
  /// shift fails, Phase1 on every block from the kept blocks' point). False
  /// (run Phase1) when the option is off, the problem has no such scalars,
  /// or the start is inside every block already.
  bool SplitPhase1(const std::vector<int>& vars, const std::vector<int>& blocks,
                   const Eigen::VectorXd& z0, double stop_t, SolveContext& ctx, SubResult* p1,
                   double* t1) const;
  SubResult Phase2(const std::vector<int>& vars, const std::vector<int>& blocks,
                   const Eigen::VectorXd& z1, SolveContext& ctx,
                   std::vector<TrailPoint>* trail = nullptr) const;
  IpoptBackendOptions o_;
};

/// Phase 1: max t s.t. G_b(z) >= t I (b in blocks), |z| <= box.
SubResult IpoptSolver::Phase1(const std::vector<int>& vars, const std::vector<int>& blocks,
                              const Eigen::VectorXd& z0, double stop_t, SolveContext& ctx,
                              double* t_out) const {
  const ReducedProblem& rp = *ctx.reduced;
  const Eigen::VectorXd zs = InsideBox(z0, o_.variable_bound);
  const double lam = LeastEigenvalue(rp, blocks, zs);
  SubResult sub;
  sub.z = zs;
  if (!std::isfinite(lam)) {
    sub.status = SolverStatus::kNumericalFailure;
    ctx.log += "phase 1: non-finite block at the start; ";
    return sub;
  }
  if (lam >= stop_t) {
    *t_out = lam;
    sub.status = SolverStatus::kSolved;
    ctx.log += "phase 1: start strictly feasible; ";
    return sub;
  }
  NlpSetup s;
  s.reduced = &rp;
  s.vars = vars;
  s.blocks = blocks;
  s.with_t = true;
  s.box = o_.variable_bound;
  s.z_start = zs;
  s.t_start = lam - (1.0 + 0.1 * std::abs(lam));
  s.stop_t = stop_t;
  const double tol = ctx.options->tolerance;
  NlpResult r;
  int status = Ipopt::Internal_Error;
  // Pivots: a converged t* < 0; barrier: t + gap < 0 (the gap is known).
  bool infeasible = false;
  if (o_.formulation == IpoptFormulation::kPivots) {
    const CallOutcome c = RunIpopt(s, tol, ctx);
    r = c.result;
    status = c.app_status;
    infeasible = r.t < 0.0;
  } else {
    // Barrier path from mu = kPhase1Mu (BarrierPath).
    PathShape shape;
    shape.reduced = &rp;
    shape.vars = vars;
    shape.blocks = blocks;
    shape.with_t = true;
    shape.box = o_.variable_bound;
    shape.cost = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(vars.size()) + 1);
    shape.cost(shape.cost.size() - 1) = -1.0;
    const PathEnd end =
        BarrierPath(shape, StartPoint(shape, zs, s.t_start), kPhase1Mu, stop_t, ctx);
    status = end.status;
    if (end.accepted) {
      PathResultInto(shape, end, zs, &r);
      infeasible = r.t + ProblemGap(shape, end.last, end.point) < 0.0;
    }
  }
  sub.z = r.have_final ? r.z : zs;
  sub.duals = r.duals;
  *t_out = r.t;
  if (r.deadline_hit) {
    sub.status = SolverStatus::kTimeLimit;
  } else if (r.early_stop) {
    sub.status = SolverStatus::kSolved;
  } else {
    sub.status = MapIpoptStatus(status);
    if (sub.status == SolverStatus::kDualInfeasible) sub.status = SolverStatus::kNumericalFailure;
    // Converged with t* < 0 but t + gap >= 0 (t* within the gap of 0):
    // neither verdict; SolveBlocks reports that.
    if (sub.status == SolverStatus::kSolved && infeasible) sub.phase1_infeasible = true;
  }
  ctx.log += std::string("phase 1: ") + (r.early_stop ? "stopped at t = " : "t* = ") +
             FormatNumber(r.t) + " (" + IpoptStatusText(status) + "); ";
  return sub;
}

/// Phase 2: min c'z s.t. G_b(z) >= 0, from a strictly feasible z1.
SubResult IpoptSolver::Phase2(const std::vector<int>& vars, const std::vector<int>& blocks,
                              const Eigen::VectorXd& z1, SolveContext& ctx,
                              std::vector<TrailPoint>* trail) const {
  const ReducedProblem& rp = *ctx.reduced;
  NlpSetup s;
  s.reduced = &rp;
  s.vars = vars;
  s.blocks = blocks;
  s.z_start = z1;
  const double tol = ctx.options->tolerance;
  NlpResult r;
  int status = Ipopt::Internal_Error;
  if (o_.formulation == IpoptFormulation::kPivots) {
    const CallOutcome c = RunIpopt(s, tol, ctx);
    r = c.result;
    status = c.app_status;
  } else {
    const double total = SumOfBlockSizes(rp, blocks);
    double obj0 = 0.0;
    for (int j : vars) obj0 += rp.cost(j) * z1(j);
    PathShape shape;
    shape.reduced = &rp;
    shape.blocks = blocks;
    // A scalar in none of these blocks (constraint generation: its LMIs are
    // all inactive) has a flat barrier: with no cost it keeps its value;
    // with a cost it stays in and makes the stage fail (unbounded here).
    std::vector<char> in_block(static_cast<std::size_t>(rp.num_reduced), 0);
    for (int b : blocks) {
      for (int j : rp.blocks[static_cast<std::size_t>(b)].vars) in_block[static_cast<std::size_t>(j)] = 1;
    }
    for (int j : vars) {
      if (in_block[static_cast<std::size_t>(j)] || rp.cost(j) != 0.0) shape.vars.push_back(j);
    }
    shape.cost.resize(static_cast<Eigen::Index>(shape.vars.size()));
    for (std::size_t i = 0; i < shape.vars.size(); ++i) {
      shape.cost(static_cast<Eigen::Index>(i)) = rp.cost(shape.vars[i]);
    }
    // mu0 < 0: the most centred mu at z1 (MostCentredMu), this as fallback.
    const double mu0 = -(1.0 + std::abs(obj0)) / std::max(1.0, total);
    // The start is the trail's first point (mu 0: not centred): the next
    // round can start from it when the added LMIs hold there but at no
    // centred point (common n = 2, N = 100).
    if (trail != nullptr) trail->assign(1, TrailPoint{0.0, z1});
    // Without the box an unbounded direction makes a stage run on without
    // converging (rate n = 8, N = 1000: the whole 2000-iteration budget went
    // into it); stages take 4-20 iterations, so 150 bounds that attempt.
    PathEnd end = BarrierPath(shape, StartPoint(shape, z1, 0.0), mu0, 2e19, ctx, 150, trail, &z1);
    if (end.status != Ipopt::Solve_Succeeded && !(end.accepted && end.last.deadline_hit) &&
        ctx.iterations < ctx.options->max_iterations) {
      // Without a box a direction of zero cost along which the blocks grow
      // leaves a barrier subproblem without a centre (constraint generation
      // on the rate grid, N = 1000: the first active set left P unbounded,
      // Restoration_Failed at |x| ~ 1e25), and an unbounded objective
      // diverges. Again with the box |z_j| <= variable_bound in the barrier.
      // Not always: with the box the path tends to the analytic centre of an
      // unbounded optimal face within the box, |z| ~ bound / 2, which on
      // constraint-generation subsets violates many inactive LMIs (rate
      // n = 16, N = 100: 69 instead of 33 LMIs active, 42 s instead of 7 s).
      ctx.log += "phase 2 without a box: " + std::string(IpoptStatusText(end.status)) +
                 "; again with the box; ";
      shape.box = o_.variable_bound;
      if (trail != nullptr) trail->assign(1, TrailPoint{0.0, z1});
      end = BarrierPath(shape, StartPoint(shape, z1, 0.0), mu0, 2e19, ctx,
                        std::numeric_limits<int>::max(), trail, &z1);
    }
    status = end.status;
    if (end.accepted) PathResultInto(shape, end, z1, &r);
  }
  SubResult sub;
  sub.z = r.have_final ? r.z : z1;
  sub.duals = r.duals;
  sub.status = r.deadline_hit ? SolverStatus::kTimeLimit : MapIpoptStatus(status);
  double obj = 0.0;
  for (int j : vars) obj += rp.cost(j) * sub.z(j);
  sub.objective = obj;
  ctx.log += std::string("phase 2: ") + IpoptStatusText(status) + "; ";
  return sub;
}

bool IpoptSolver::SplitPhase1(const std::vector<int>& vars, const std::vector<int>& blocks,
                              const Eigen::VectorXd& z0, double stop_t, SolveContext& ctx,
                              SubResult* p1, double* t1) const {
  if (!o_.phase1_epigraph_split) return false;
  const ReducedProblem& rp = *ctx.reduced;
  // A start inside every block is returned unchanged by Phase1 (a warm
  // start of a feasibility problem must come back as it was).
  if (LeastEigenvalue(rp, blocks, InsideBox(z0, o_.variable_bound)) >= stop_t) return false;
  const EpigraphSplit split = SplitEpigraph(rp, vars, blocks);
  if (split.dropped_blocks.empty()) return false;
  ctx.log += "phase 1 without " + std::to_string(split.dropped_blocks.size()) +
             " epigraph blocks; ";
  if (split.kept_blocks.empty()) {
    *p1 = SubResult();
    p1->z = z0;
    p1->status = SolverStatus::kSolved;
    *t1 = stop_t;
  } else {
    *p1 = Phase1(split.kept_vars, split.kept_blocks, z0, stop_t, ctx, t1);
    // A failure or a certificate of the kept blocks is the whole answer
    // (the certificate's multipliers on the dropped blocks are zero).
    if (p1->status != SolverStatus::kSolved || p1->phase1_infeasible || !(*t1 > 0.0)) return true;
  }
  // The dropped blocks inside by the kept blocks' margin (t1, at least
  // stop_t): measured against stop_t, 10 and 100 stop_t (capped at t1) on
  // nine benchmark cases, this took the fewest Ipopt iterations on seven.
  const double tau = std::max(stop_t, *t1);
  const double shift = EpigraphShift(rp, split, p1->z, tau);
  // The fall-backs run Phase1 on every block from the kept blocks' point.
  const auto again = [&](const std::string& why) {
    ctx.log += "epigraph shift " + why + ", phase 1 again with every block; ";
    const Eigen::VectorXd from = p1->z;
    *p1 = Phase1(vars, blocks, from, stop_t, ctx, t1);
    return true;
  };
  if (!std::isfinite(shift)) return again("not computable");
  const Eigen::VectorXd z = p1->z + shift * split.direction;
  // |z_j| of the moved scalars only (unused scalars of a warm start may be
  // large and are not this shift's doing).
  const double moved = z.cwiseProduct(split.direction).cwiseAbs().maxCoeff();
  if (!(moved < 0.9 * o_.variable_bound)) {
    return again("beyond the box (" + FormatNumber(moved) + ")");
  }
  const double lam = LeastEigenvalue(rp, blocks, z);
  // The kept blocks are inside by t1 <= tau, the dropped ones by tau.
  if (!(lam > 0.5 * *t1)) return again("left a block at " + FormatNumber(lam));
  p1->z = z;
  *t1 = lam;
  return true;
}

SubResult IpoptSolver::SolveBlocks(const std::vector<int>& vars, const std::vector<int>& blocks,
                                   const Eigen::VectorXd& z0, bool has_cost, SolveContext& ctx,
                                   std::vector<TrailPoint>* trail) const {
  // Phase 1 stops once the point is inside by 1e-3 of the data's scale:
  // enough for the verdict's rounding allowance (~1e-14 relative) and for
  // phase 2 to start away from the boundary.
  double scale = 1.0;
  for (int b : blocks) {
    const ReducedBlock& rb = ctx.reduced->blocks[static_cast<std::size_t>(b)];
    scale = std::max(scale, rb.constant.cwiseAbs().maxCoeff());
  }
  double t1 = 0.0;
  const double stop_t = 1e-3 * scale;
  SubResult p1;
  if (!SplitPhase1(vars, blocks, z0, stop_t, ctx, &p1, &t1)) {
    p1 = Phase1(vars, blocks, z0, stop_t, ctx, &t1);
  }
  if (p1.status != SolverStatus::kSolved || p1.phase1_infeasible) {
    if (p1.phase1_infeasible) p1.status = SolverStatus::kPrimalInfeasible;
    return p1;
  }
  if (!(t1 > 0.0)) {
    // Phase 1 converged to t* = 0 (to roundoff): the set has no interior
    // point; neither verdict can be claimed from here.
    p1.status = SolverStatus::kNumericalFailure;
    ctx.log += "phase 1: no strictly feasible point (t* <= 0 without certificate); ";
    return p1;
  }
  if (!has_cost) return p1;
  return Phase2(vars, blocks, p1.z, ctx, trail);
}

void CheckBackendOptions(const IpoptBackendOptions& o, const LmiSolveOptions& options) {
  const std::string source = "ipopt solver options";
  if (!(o.variable_bound > 0.0) || !std::isfinite(o.variable_bound)) {
    ThrowInputError(source, "variable_bound", "must be finite and positive",
                    FormatNumber(o.variable_bound));
  }
  if (o.constraint_generation_batch <= 0) {
    ThrowInputError(source, "constraint_generation_batch", "must be positive",
                    std::to_string(o.constraint_generation_batch));
  }
  if (!(o.constraint_generation_max_cosine > 0.0 && o.constraint_generation_max_cosine <= 1.0)) {
    ThrowInputError(source, "constraint_generation_max_cosine", "must be in (0, 1]",
                    FormatNumber(o.constraint_generation_max_cosine));
  }
  if (!(o.constraint_generation_early_gap >= 0.0) || !std::isfinite(o.constraint_generation_early_gap)) {
    ThrowInputError(source, "constraint_generation_early_gap", "must be finite and >= 0",
                    FormatNumber(o.constraint_generation_early_gap));
  }
  CheckSolveOptions(options, source);
}

LmiSolution IpoptSolver::Solve(const LmiProblem& problem, const LmiSolveOptions& options) {
  CheckBackendOptions(o_, options);
  const Clock::time_point start = Clock::now();
  const auto elapsed = [&start] {
    return std::chrono::duration<double>(Clock::now() - start).count();
  };
  LmiSolution sol;
  sol.solver = name();
  const int nx = problem.num_scalars();
  sol.x = Eigen::VectorXd::Zero(nx);
  if (problem.lmis().empty() || nx == 0) {
    sol.status = SolverStatus::kInvalidProblem;
    sol.raw_status = "ipopt backend needs at least one LMI and one decision scalar";
    sol.seconds = elapsed();
    return sol;
  }
  if (options.warm_start != nullptr && options.warm_start->x.size() != nx) {
    ThrowInputError("ipopt solver options", "warm_start.x",
                    "has the wrong size (expected " + std::to_string(nx) + ")",
                    std::to_string(options.warm_start->x.size()));
  }

  std::lock_guard<std::mutex> lock(IpoptMutex());
  const ReducedProblem rp = ReduceProblem(problem);
  if (!rp.equalities_consistent) {
    sol.status = SolverStatus::kPrimalInfeasible;
    sol.x = rp.x0;
    sol.raw_status = "equality constraints inconsistent (least-squares residual " +
                     FormatNumber(rp.equality_residual) + "); Ipopt not called";
    sol.seconds = elapsed();
    return sol;
  }
  SolveContext ctx;
  ctx.reduced = &rp;
  ctx.options = &options;
  ctx.linear_solver = o_.linear_solver;
  if (std::isfinite(options.time_limit_seconds)) {
    ctx.deadline = start + std::chrono::duration_cast<Clock::duration>(
                               std::chrono::duration<double>(options.time_limit_seconds));
  }

  // NLP variables: the reduced scalars that appear in some block. A scalar
  // in no block with a nonzero cost makes the objective unbounded.
  std::vector<int> vars;
  bool free_direction_with_cost = false;
  const double c_scale = std::max(1.0, rp.cost.size() > 0 ? rp.cost.cwiseAbs().maxCoeff() : 0.0);
  for (int j = 0; j < rp.num_reduced; ++j) {
    if (rp.used[static_cast<std::size_t>(j)]) {
      vars.push_back(j);
    } else if (std::abs(rp.cost(j)) > 1e-12 * c_scale) {
      free_direction_with_cost = true;
    }
  }
  bool has_cost = false;
  for (int j : vars) has_cost = has_cost || rp.cost(j) != 0.0;

  Eigen::VectorXd z0 = Eigen::VectorXd::Zero(rp.num_reduced);
  if (options.warm_start != nullptr) {
    const Eigen::VectorXd dx = options.warm_start->x - rp.x0;
    z0 = rp.T.size() == 0 ? dx : Eigen::VectorXd(rp.T.transpose() * dx);
    if (!z0.allFinite()) {
      ThrowInputError("ipopt solver options", "warm_start.x", "has a NaN or infinite entry");
    }
  }

  // Blocks: required always; sampled lazily when there are many of them.
  std::vector<int> required;
  std::vector<int> sampled;
  for (int b = 0; b < static_cast<int>(problem.lmis().size()); ++b) {
    (problem.lmis()[static_cast<std::size_t>(b)].role == LmiRole::kSampled ? sampled : required)
        .push_back(b);
  }
  // LMIs added per round: the option, but at least twice the largest block
  // (measured at n = 12, N = 100: batches of 16 took 3 rounds, each
  // re-running the barrier path; the active set ends near 3n-4n LMIs).
  int batch_size = o_.constraint_generation_batch;
  for (const ReducedBlock& rb : rp.blocks) {
    batch_size = std::max(batch_size, 2 * static_cast<int>(rb.constant.rows()));
  }
  const bool use_cg = o_.constraint_generation_threshold >= 0 &&
                      static_cast<int>(sampled.size()) > o_.constraint_generation_threshold;
  std::vector<int> active;
  std::vector<char> in_active(problem.lmis().size(), 0);
  for (int b : required) in_active[static_cast<std::size_t>(b)] = 1;
  if (!use_cg) {
    for (int b : sampled) in_active[static_cast<std::size_t>(b)] = 1;
  } else {
    std::vector<int> first;
    if (options.warm_start != nullptr) {
      for (int b : options.warm_start->active_lmis) {
        if (b >= 0 && b < static_cast<int>(in_active.size())) first.push_back(b);
      }
    }
    // Evenly spaced sampled LMIs.
    const int batch = batch_size;
    const int ns = static_cast<int>(sampled.size());
    for (int i = 0; i < std::min(batch, ns); ++i) {
      first.push_back(sampled[static_cast<std::size_t>(
          (static_cast<long long>(i) * ns) / std::min(batch, ns))]);
    }
    for (int b : first) in_active[static_cast<std::size_t>(b)] = 1;
  }
  for (int b = 0; b < static_cast<int>(in_active.size()); ++b) {
    if (in_active[static_cast<std::size_t>(b)]) active.push_back(b);
  }

  // The inactive sampled LMIs violated at z (least eigenvalue below minus
  // the solve tolerance relative to the block's scale), most violated first.
  const auto violators = [&](const Eigen::VectorXd& z) {
    std::vector<std::pair<double, int>> v;
    for (int b : sampled) {
      if (in_active[static_cast<std::size_t>(b)]) continue;
      const ReducedBlock& rb = rp.blocks[static_cast<std::size_t>(b)];
      const double lam = MinEigenvalue(rp, b, z);
      const double tol_b =
          (has_cost ? options.tolerance : 0.0) * std::max(1.0, rb.constant.cwiseAbs().maxCoeff());
      if (!(lam > (has_cost ? -tol_b : 0.0))) v.emplace_back(lam, b);
    }
    std::sort(v.begin(), v.end());
    return v;
  };
  // Checked early on each round's path (constraint_generation_early_gap):
  // the first round's optimum violates most of what is added, and the path
  // to it was run to the full tolerance for nothing.
  std::vector<std::pair<double, int>> early_violated;
  if (use_cg && has_cost && o_.constraint_generation_early_gap > 0.0) {
    ctx.early_gap = o_.constraint_generation_early_gap;
    ctx.early_check = [&](const Eigen::VectorXd& z) {
      early_violated = violators(z);
      return !early_violated.empty();
    };
  }
  SubResult sub;
  int rounds = 0;
  std::vector<TrailPoint> trail;
  std::vector<int> added;
  for (;;) {
    ++rounds;
    // After a round: instead of phase 1 from the last optimum (at which the
    // added LMIs are violated) and phase 2 from its start, phase 2 from the
    // most advanced centred point of the last round's path at which every
    // added LMI is inside by 1e-3 of its scale (phase 1's stop) and every
    // old one, inside at every centred point, is still positive definite
    // when recomputed from z (by 1e-9 of its scale). Measured (docs/ipopt_backend.md):
    // common n = 16, N = 100: 452 -> 378 Ipopt iterations; rate n = 12,
    // N = 100: 132 -> 89; synthesis n = 12, N = 100: 179 -> 135; same
    // optima and verdicts.
    const TrailPoint* warm = nullptr;
    if (o_.constraint_generation_reuse_path && has_cost && !added.empty()) {
      for (auto it = trail.rbegin(); it != trail.rend() && warm == nullptr; ++it) {
        bool inside = true;
        for (int b : active) {
          const ReducedBlock& rb = rp.blocks[static_cast<std::size_t>(b)];
          const bool is_new = std::find(added.begin(), added.end(), b) != added.end();
          const double margin =
              (is_new ? 1e-3 : 1e-9) * std::max(1.0, rb.constant.cwiseAbs().maxCoeff());
          if (!(MinEigenvalue(rp, b, it->z) >= margin)) {
            inside = false;
            break;
          }
        }
        if (inside) warm = &*it;
      }
    }
    if (warm != nullptr) {
      ctx.log += warm->mu > 0.0 ? "phase 2 from the last path's point at mu = " + FormatNumber(warm->mu) + "; "
                                : std::string("phase 2 from the last path's start; ");
      const TrailPoint from = *warm;
      // From the most centred mu at that point (MostCentredMu), not its own
      // mu: the added LMIs are not centred there (common n = 12, N = 100:
      // 228 Ipopt iterations against 250 from the trail's mu).
      sub = Phase2(vars, active, from.z, ctx, &trail);
      // Again from phase 1 only when that can still help: not at the
      // iteration or time limit, and not for an unbounded subproblem.
      if (sub.status != SolverStatus::kSolved && sub.status != SolverStatus::kTimeLimit &&
          sub.status != SolverStatus::kDualInfeasible &&
          ctx.iterations < ctx.options->max_iterations && Clock::now() < ctx.deadline) {
        ctx.log += "again from phase 1; ";
        sub = SolveBlocks(vars, active, z0, has_cost, ctx, &trail);
      }
    } else {
      sub = SolveBlocks(vars, active, z0, has_cost, ctx, &trail);
    }
    if (!use_cg || sub.status != SolverStatus::kSolved) break;
    // Check every inactive sampled LMI at the subproblem's solution (or at
    // the early check's point, where some were violated); add the most
    // violated ones.
    const bool early = ctx.interrupted;
    ctx.interrupted = false;
    const std::vector<std::pair<double, int>> violated = early ? early_violated : violators(sub.z);
    ctx.log += "round " + std::to_string(rounds) + (early ? " (early check)" : "") + ": " +
               std::to_string(active.size()) + " active, " + std::to_string(violated.size()) +
               " violated" +
               (violated.empty() ? std::string() : " (least eigenvalue " + FormatNumber(violated[0].first) + ")") +
               "; ";
    if (violated.empty()) break;
    // At most batch_size of them, no two with nearly parallel cuts
    // (cut_selection.h).
    added = SelectDiverseCuts(rp, violated, sub.z, batch_size,
                              o_.constraint_generation_max_cosine);
    for (int b : added) {
      in_active[static_cast<std::size_t>(b)] = 1;
      active.push_back(b);
    }
    std::sort(active.begin(), active.end());
    z0 = sub.z;
  }

  // Into the interior by a tenth of the solve tolerance in the objective
  // (interior_step.h): LMIs binding with large multipliers end the path
  // inside by less than the verdict's rounding allowance. Towards the last
  // path's start, inside every LMI of that path (the barrier formulation's
  // trail; the pivots formulation keeps none). Not from an optimum at the
  // variable box (reported as unbounded below), not to a point at it, and
  // not when an LMI left out by constraint generation would become violated
  // there (the least slack over all LMIs rises, but a tolerated one below 0
  // could make another fall below its tolerance).
  const auto at_box = [&](const Eigen::VectorXd& z) {
    return z.size() > 0 && z.cwiseAbs().maxCoeff() >= 0.5 * o_.variable_bound;
  };
  if (o_.interior_step && has_cost && sub.status == SolverStatus::kSolved && !trail.empty() &&
      !at_box(sub.z)) {
    const double budget =
        0.1 * options.tolerance * (1.0 + std::abs(rp.cost.dot(sub.z) + rp.cost_offset));
    const ipopt_internal::InteriorStep step = StepInside(rp, sub.z, trail.front().z, budget);
    const bool keep = step.taken && !at_box(step.z) && (!use_cg || violators(step.z).empty());
    ctx.log += std::string("interior step ") + (keep ? "" : "not taken ") + "(theta " +
               FormatNumber(step.theta) + ", least scaled slack " + FormatNumber(step.slack_before) +
               " -> " + FormatNumber(step.slack_after) + "); ";
    if (keep) sub.z = step.z;
  }

  sol.x = rp.Expand(sub.z);
  sol.lmi_duals = sub.duals;
  if (sol.lmi_duals.size() != problem.lmis().size()) sol.lmi_duals.clear();
  if (sub.status == SolverStatus::kPrimalInfeasible && !sol.lmi_duals.empty() &&
      std::all_of(sol.lmi_duals.begin(), sol.lmi_duals.end(),
                  [](const Eigen::MatrixXd& Z) { return Z.allFinite(); })) {
    // The phase-1 multipliers satisfy the dual equations to the rounding of
    // the last iterate; corrected within their range they do to the
    // rounding of the inner products (lpv/lmi/certificate_polish.h).
    CertificatePolishReport polish;
    sol.lmi_duals = PolishCertificate(problem, sol.lmi_duals, VerdictOptions(), &polish);
    if (polish.applied) {
      ctx.log += "certificate polished (certified radius " + FormatNumber(polish.radius_before) +
                 " -> " + FormatNumber(polish.radius_after) + "); ";
    } else if (polish.attempted) {
      ctx.log += "certificate not polished: " + polish.note + "; ";
    }
  }
  if (!sol.lmi_duals.empty()) sol.equality_duals = rp.EqualityDuals(problem, sol.lmi_duals);
  if (use_cg) sol.active_lmis = active;
  sol.primal_objective = problem.objective().dot(sol.x) + problem.objective_constant();
  if (!sol.lmi_duals.empty() && sub.status == SolverStatus::kSolved && has_cost) {
    // Dual value of min c'z s.t. G_b(z) >= 0: offset - sum_b <Z_b, G_b0>.
    double d = rp.cost_offset;
    for (std::size_t b = 0; b < rp.blocks.size(); ++b) {
      d -= rp.blocks[b].constant.cwiseProduct(sol.lmi_duals[b]).sum();
    }
    sol.dual_objective = d;
  }
  sol.status = sub.status;
  if (sol.status == SolverStatus::kSolved && has_cost && o_.formulation == IpoptFormulation::kBarrier &&
      at_box(sub.z)) {
    // The objective kept decreasing up to the variable box.
    sol.status = SolverStatus::kDualInfeasible;
    ctx.log += "the optimum lies at the variable bound (objective unbounded below); ";
  }
  if (sol.status == SolverStatus::kSolved && free_direction_with_cost) {
    sol.status = SolverStatus::kDualInfeasible;
    ctx.log += "a scalar with nonzero cost appears in no LMI (objective unbounded); ";
  }
  sol.iterations = ctx.iterations;
  sol.subproblems = ctx.calls;
  if (ctx.dense_calls > 0) {
    ctx.log += "dense LDL' in " + std::to_string(ctx.dense_calls) + " of " +
               std::to_string(ctx.calls) + " Ipopt calls (" +
               std::to_string(ctx.dense_factorizations) + " factorisations); ";
  }
  sol.raw_status = ctx.log;
  sol.seconds = elapsed();
  return sol;
}

}  // namespace

const char* IpoptFormulationName(IpoptFormulation f) {
  return f == IpoptFormulation::kPivots ? "pivots" : "barrier";
}

const char* IpoptLinearSolverName(IpoptLinearSolver s) {
  switch (s) {
    case IpoptLinearSolver::kDense:
      return "dense";
    case IpoptLinearSolver::kMumps:
      return "mumps";
    case IpoptLinearSolver::kAuto:
      break;
  }
  return "auto";
}

std::unique_ptr<LmiSolver> MakeIpoptSolver(const IpoptBackendOptions& options) {
  return std::make_unique<IpoptSolver>(options);
}

}  // namespace lpv

// Ipopt's timing clocks, replaced for the processes that load liblpv.
//
// Ipopt 3.11 times every algorithm step unconditionally (TimedTask Start
// and End around the linear solves, the evaluations, the line search, ...)
// with Ipopt::CpuTime() and Ipopt::SysTime(), both getrusage(RUSAGE_SELF)
// system calls, even when no statistics are printed: a large part of each
// iteration's time on small problems (measured: docs/ipopt_backend.md,
// "Ipopt's clocks").
//
// libipopt.so calls both through its PLT (objdump: 159 and 149 call sites
// to CpuTime@plt and SysTime@plt), so these definitions, exported by
// liblpv, which comes before libipopt in the lookup order of every program
// linked against lpv alone, take their place for the whole process. Ipopt's
// "CPU time" is then the monotonic wall clock (clock_gettime through the
// vDSO, no system call) and its system time 0: Ipopt's timing statistics
// and its max_cpu_time option then measure elapsed time. The LMI backend
// uses neither (its time limit is its own deadline). A program that lists
// libipopt before liblpv when linking keeps Ipopt's own clocks (only slower).
// They are defined in this file, not a file of their own, so that a static
// liblpv.a links them into every program that uses the Ipopt backend.
namespace Ipopt {

Number CpuTime() {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<Number>(t.tv_sec) + 1e-9 * static_cast<Number>(t.tv_nsec);
}

Number SysTime() { return 0.0; }

}  // namespace Ipopt
