// The barrier path (barrier_path.h).
#include "solvers/ipopt/barrier_path.h"

#include <IpIpoptApplication.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>

#include "lpv/core/error.h"
#include "lpv/lmi/svec.h"
#include "solvers/ipopt/ipopt_status.h"

namespace lpv::ipopt_internal {
namespace {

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
/// (docs/ipopt_backend.md, the centring stop).
constexpr double kDecrementStop = 0.5;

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

/// A barrier path being run: its stages one after the other (Run), each
/// formed at the path's point (RunStage), accepted or not (Accept), and the
/// path's stopping tests after each accepted stage (Done).
class PathRun {
 public:
  PathRun(const PathShape& shape, const BarrierPoint& start, double stop_t, SolveContext& ctx,
          int stage_cap, std::vector<TrailPoint>* trail, const Eigen::VectorXd* z_template)
      : shape_(shape), ctx_(ctx), stop_t_(stop_t), stage_cap_(stage_cap), trail_(trail),
        z_template_(z_template), total_(SumOfBlockSizes(*shape.reduced, shape.blocks)) {
    end_.point = start;
  }

  PathEnd Run(double mu0) {
    ctx_.interrupted = false;  // set only by this path's early check
    for (double mu = mu0;;) {
      if (!RunStage(&mu) || !Accept(mu) || Done(mu)) break;
    }
    return std::move(end_);
  }

 private:
  /// One stage at the path's point: rebased on the previous stage's end
  /// when it allows (ScaledStage::Rebase: no QR; rate n = 16, N = 2: Build
  /// was 30 % of the time), else built from the original data; mu the most
  /// centred one for a negative *mu, the predictor's after a centred stage.
  /// False when no stage could be formed or Ipopt returned no point.
  bool RunStage(double* mu) {
    stage_ = ScaledStage();
    rebased_ = prev_end_.valid && stage_.Rebase(prev_stage_, prev_end_);
    if (!rebased_ && !stage_.Build(shape_, end_.point)) {
      end_.status = Ipopt::Error_In_Step_Computation;
      ctx_.log += "scaled stage not built at mu = " + FormatNumber(*mu) + "; ";
      return false;
    }
    if (*mu < 0.0) *mu = MostCentredMu(stage_, -*mu);
    const Eigen::Index nu = end_.point.u.size();
    const Eigen::VectorXd w0 =
        mu_prev_ > 0.0 ? Predict(stage_, mu_prev_, mu) : Eigen::VectorXd::Zero(nu);
    stage_.ScaleCost(1.0 / *mu);
    StageSetup& setup = stage_.mutable_setup();
    setup.w_start = w0;
    setup.decrement_stop = kDecrementStop;
    setup.deadline = ctx_.deadline;
    if (shape_.with_t) {
      // t = t_k + e_t' R^{-1} w: the last row of R^{-1}, R^{-T} e_t.
      Eigen::VectorXd e = Eigen::VectorXd::Zero(nu);
      e(nu - 1) = 1.0;
      setup.t_direction = stage_.StepTranspose(e);
      setup.t_offset = end_.point.u(nu - 1);
      setup.stop_t = stop_t_;
    }
    Ipopt::SmartPtr<StageNlp> nlp = new StageNlp(setup);
    int iterations = 0;
    app_status_ = OptimizeTnlp(Ipopt::SmartPtr<Ipopt::TNLP>(nlp), kCenteringTolerance, ctx_,
                               &iterations, stage_cap_);
    r_ = nlp->result();
    stage_end_ = StageEnd();
    nlp->TakeEnd(&stage_end_);
    end_.status = app_status_;
    if (!r_.have_final) return false;
    // Back to the units of c'w - mu log det.
    r_.gap *= *mu;
    r_.gap_scalars *= *mu;
    for (Eigen::MatrixXd& Z : r_.Z) Z *= *mu;
    r_.zs *= *mu;
    if (ctx_.options->verbose) {
      std::printf("lpv ipopt stage (%s): mu %.3e, %d iterations, %s%s, decrement %.3e, gap %.3e\n",
                  rebased_ ? "rebased" : "built", *mu, iterations, IpoptStatusText(app_status_),
                  r_.centred ? " (centred)" : "", r_.decrement, r_.gap);
    }
    return true;
  }

  /// Moves the path to the stage's end unless the path stalled there; false
  /// when the path ends (stalled, stopped early, deadline, Ipopt failed).
  bool Accept(double mu) {
    if (end_.accepted && Stalled(r_, end_.last)) {
      end_.status = Ipopt::Search_Direction_Becomes_Too_Small;
      ctx_.log += "barrier path stalled at mu = " + FormatNumber(mu) + " (last gap " +
                  FormatNumber(end_.last.gap) + "); ";
      return false;
    }
    end_.point = stage_.Advance(end_.point, r_.w, r_.Z, r_.zs);
    prev_stage_ = std::move(stage_);
    prev_end_ = std::move(stage_end_);
    if (!r_.duals_exact) {
      // mu G^{-1} does not satisfy the dual equations: the next stage's cost
      // must not be taken from it.
      end_.point.Z.clear();
      end_.point.box_lower.resize(0);
      end_.point.box_upper.resize(0);
    }
    end_.last = r_;
    end_.accepted = true;
    if (r_.early_stop || r_.deadline_hit || !StageOk(app_status_, r_)) return false;
    end_.status = Ipopt::Solve_Succeeded;
    mu_prev_ = mu;
    if (trail_ != nullptr && r_.centred && z_template_ != nullptr) {
      trail_->push_back(TrailPoint{mu, ReducedZ()});
    }
    return true;
  }

  /// The stopping tests after an accepted stage at mu.
  bool Done(double mu) {
    const Eigen::Index nu = end_.point.u.size();
    const double tol = ctx_.options->tolerance;
    double objective = shape_.cost.dot(end_.point.u);
    const double gap = ProblemGap(shape_, r_, end_.point);
    if (shape_.with_t) {
      // max t <= t + gap: once that is negative the corrected duals are
      // already an infeasibility certificate (verified by lpv/lmi/verdict.h).
      if (end_.point.u(nu - 1) + gap < 0.0) return true;
      objective = end_.point.u(nu - 1);
    }
    if (PathDone(gap, tol, objective)) return true;
    if (!shape_.with_t && r_.centred && ctx_.early_check && z_template_ != nullptr &&
        gap <= ctx_.early_gap * (1.0 + std::abs(objective))) {
      if (ctx_.early_check(ReducedZ())) {
        ctx_.interrupted = true;
        return true;
      }
    }
    if (!std::isfinite(gap) && mu * total_ < 1e-3 * tol * (1.0 + std::abs(objective))) {
      // mu is far below where the gap should have closed, and it is still
      // unknown (the stages end with decrement >= 1): no optimum to claim.
      end_.status = Ipopt::Search_Direction_Becomes_Too_Small;
      ctx_.log += "barrier path exhausted at mu = " + FormatNumber(mu) + " without a known gap; ";
      return true;
    }
    return false;
  }

  /// The reduced z of the current point (the path's scalars set in the template).
  Eigen::VectorXd ReducedZ() const {
    Eigen::VectorXd z = *z_template_;
    for (std::size_t i = 0; i < shape_.vars.size(); ++i) {
      z(shape_.vars[i]) = end_.point.u(static_cast<Eigen::Index>(i));
    }
    return z;
  }

  const PathShape& shape_;
  SolveContext& ctx_;
  const double stop_t_;
  const int stage_cap_;
  std::vector<TrailPoint>* trail_;
  const Eigen::VectorXd* z_template_;
  const double total_;
  PathEnd end_;
  double mu_prev_ = 0.0;  // mu of the last centred stage (0: none)
  ScaledStage prev_stage_;
  StageEnd prev_end_;
  // The stage being run.
  ScaledStage stage_;
  StageEnd stage_end_;
  StageResult r_;
  int app_status_ = Ipopt::Internal_Error;
  bool rebased_ = false;
};

}  // namespace

double SumOfBlockSizes(const ReducedProblem& rp, const std::vector<int>& blocks) {
  double total = 0.0;
  for (int b : blocks) total += static_cast<double>(rp.blocks[static_cast<std::size_t>(b)].constant.rows());
  return total;
}

double ProblemGap(const PathShape& shape, const StageResult& r, const BarrierPoint& p) {
  if (!(shape.box < 1e19) || p.box_lower.size() == 0) return r.gap;
  const Eigen::VectorXd res = p.box_lower - p.box_upper;
  const Eigen::Index nv = res.size();
  return r.gap - r.gap_scalars - res.dot(p.u.head(nv)) + shape.box * res.cwiseAbs().sum();
}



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

PathEnd BarrierPath(const PathShape& shape, const BarrierPoint& start, double mu0,
                    double stop_t, SolveContext& ctx, int stage_cap,
                    std::vector<TrailPoint>* trail, const Eigen::VectorXd* z_template) {
  return PathRun(shape, start, stop_t, ctx, stage_cap, trail, z_template).Run(mu0);
}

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

}  // namespace lpv::ipopt_internal
