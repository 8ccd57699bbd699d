#include "solvers/ipopt/scaled_stage.h"

#include <Eigen/Cholesky>
#include <Eigen/Dense>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <limits>

namespace lpv::ipopt_internal {
bool ScaledStage::Build(const PathShape& shape, const BarrierPoint& base) {
  shape_ = &shape;
  const ReducedProblem& rp = *shape.reduced;
  const Eigen::Index nv = static_cast<Eigen::Index>(shape.vars.size());
  const Eigen::Index nu = nv + (shape.with_t ? 1 : 0);
  const bool box = shape.box < 1e19;
  std::vector<int> col_of_var(static_cast<std::size_t>(rp.num_reduced), -1);
  for (Eigen::Index i = 0; i < nv; ++i) {
    col_of_var[static_cast<std::size_t>(shape.vars[static_cast<std::size_t>(i)])] = static_cast<int>(i);
  }
  const std::size_t nb = shape.blocks.size();
  C_.assign(nb, Eigen::MatrixXd());
  Ci_.assign(nb, Eigen::MatrixXd());
  Eigen::Index rows = 0;
  for (std::size_t bi = 0; bi < nb; ++bi) {
    const Eigen::MatrixXd& G = base.G[bi];
    if (!G.allFinite()) return false;
    Eigen::LLT<Eigen::MatrixXd> llt(G);
    if (llt.info() != Eigen::Success) return false;
    C_[bi] = llt.matrixL();
    Ci_[bi] = Eigen::MatrixXd::Identity(G.rows(), G.cols());
    C_[bi].triangularView<Eigen::Lower>().solveInPlace(Ci_[bi]);
    if (!Ci_[bi].allFinite()) return false;
    rows += SvecSize(G.rows());
  }
  if (box) {
    slack_lo_ = shape.box - base.u.head(nv).array();
    slack_hi_ = shape.box + base.u.head(nv).array();
    if (nv > 0 && (!(slack_lo_.minCoeff() > 0.0) || !(slack_hi_.minCoeff() > 0.0))) return false;
    rows += 2 * nv;
  }
  if (rows < nu) return false;

  // V: svec(C^{-1} G_i C^{-T}) per block and column; the box rows -1/(box - z)
  // and 1/(box + z).
  Eigen::MatrixXd V = Eigen::MatrixXd::Zero(rows, nu);
  Eigen::Index r0 = 0;
  for (std::size_t bi = 0; bi < nb; ++bi) {
    const ReducedBlock& rb = rp.blocks[static_cast<std::size_t>(shape.blocks[bi])];
    const Eigen::MatrixXd& Ci = Ci_[bi];
    const Eigen::Index m = Ci.rows();
    for (std::size_t t = 0; t < rb.vars.size(); ++t) {
      const int c = col_of_var[static_cast<std::size_t>(rb.vars[t])];
      if (c < 0) continue;
      const Eigen::MatrixXd W = Ci * (rb.terms[t] * Ci.transpose());
      SvecInto(W, V.col(c).data() + r0);
    }
    if (shape.with_t) {
      const Eigen::MatrixXd W = -(Ci * Ci.transpose());
      SvecInto(W, V.col(nu - 1).data() + r0);
    }
    r0 += SvecSize(m);
  }
  if (box) {
    for (Eigen::Index i = 0; i < nv; ++i) {
      V(r0++, i) = -1.0 / slack_lo_(i);
      V(r0++, i) = 1.0 / slack_hi_(i);
    }
  }
  if (!V.allFinite()) return false;
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(V);
  R_ = qr.matrixQR().topRows(nu).triangularView<Eigen::Upper>();
  const double rmax = R_.diagonal().cwiseAbs().maxCoeff();
  if (!(rmax > 0.0) || !std::isfinite(rmax)) return false;
  // Rank deficient: a column in no block gives |R_ii| at roundoff (measured
  // 3e-20 rmax). Ill-conditioned but full-rank late stages reach 9e-15 rmax
  // (synthesis n = 8, N = 100 at mu = 5e-9 with the box), which a threshold
  // of 1e-14 rmax refused as rank deficient, ending the path in
  // numerical_failure; 4 eps rmax separates the two.
  for (Eigen::Index i = 0; i < nu; ++i) {
    if (!(std::abs(R_(i, i)) > 4.0 * std::numeric_limits<double>::epsilon() * rmax)) return false;
  }
  const Eigen::MatrixXd Q = qr.householderQ() * Eigen::MatrixXd::Identity(rows, nu);

  // The stage problem: Ghat_b(w) = I + smat(Q_b w), box blocks 1 + Q_s w.
  setup_ = StageSetup();
  setup_.n = nu;
  r0 = 0;
  for (std::size_t bi = 0; bi < nb; ++bi) {
    const Eigen::Index m = Ci_[bi].rows();
    StageBlock blk;
    blk.m = m;
    blk.Q = Q.middleRows(r0, SvecSize(m));
    setup_.blocks.push_back(std::move(blk));
    r0 += SvecSize(m);
  }
  if (box) setup_.Qs = Q.middleRows(r0, 2 * nv);
  // Cost R^{-T} c: as Q' y from dual-feasible multipliers when there are
  // some (c = V' y with y = [svec(C' Z C); s u]), directly otherwise.
  if (base.Z.size() == nb && (!box || base.box_lower.size() == nv)) {
    Eigen::VectorXd y(rows);
    r0 = 0;
    for (std::size_t bi = 0; bi < nb; ++bi) {
      const Eigen::Index m = Ci_[bi].rows();
      const Eigen::MatrixXd Zw = C_[bi].transpose() * base.Z[bi] * C_[bi];
      SvecInto(Zw, y.data() + r0);
      r0 += SvecSize(m);
    }
    if (box) {
      for (Eigen::Index i = 0; i < nv; ++i) {
        y(r0++) = slack_lo_(i) * base.box_lower(i);
        y(r0++) = slack_hi_(i) * base.box_upper(i);
      }
    }
    // y must satisfy the dual equations c = V'y to roundoff (relative to
    // |V|'|y|); otherwise Q'y would be the cost of another problem.
    const double residual = (V.transpose() * y - shape.cost).norm();
    const double size =
        shape.cost.norm() + (V.cwiseAbs().transpose() * y.cwiseAbs()).norm();
    if (residual <= 1e-8 * size) {
      setup_.cost = Q.transpose() * y;
    } else {
      setup_.cost = R_.transpose().triangularView<Eigen::Lower>().solve(shape.cost);
    }
  } else {
    setup_.cost = R_.transpose().triangularView<Eigen::Lower>().solve(shape.cost);
  }
  cost_ = setup_.cost;
  rebases_ = 0;
  return setup_.cost.allFinite();
}

bool ScaledStage::Rebase(const ScaledStage& prev, const StageEnd& end) {
  if (&prev == this || prev.rebases_ >= kMaxRebases) return false;
  const StageSetup& ps = prev.setup_;
  const std::size_t nb = ps.blocks.size();
  if (!end.valid || end.L.size() != nb || end.V.size() != nb || end.H.rows() != ps.n ||
      (ps.Qs.rows() > 0 && end.slack.size() != ps.Qs.rows())) {
    return false;
  }
  const Eigen::LLT<Eigen::MatrixXd> llt(end.H.selfadjointView<Eigen::Lower>());
  if (llt.info() != Eigen::Success) return false;
  // Rt = R~ (upper), H = Rt' Rt.
  const Eigen::MatrixXd Rt = llt.matrixU();
  const Eigen::VectorXd d = Rt.diagonal().cwiseAbs();
  if (!(d.minCoeff() > 0.0) || !Rt.allFinite()) return false;
  if (!(llt.rcond() >= 1e-8)) return false;
  shape_ = prev.shape_;
  setup_ = StageSetup();
  setup_.n = ps.n;
  C_.resize(nb);
  Ci_.resize(nb);
  for (std::size_t bi = 0; bi < nb; ++bi) {
    const Eigen::MatrixXd& L = end.L[bi];
    StageBlock blk;
    blk.m = ps.blocks[bi].m;
    // V R~^{-1}: X Rt = V, a triangular solve from the right.
    blk.Q = Rt.triangularView<Eigen::Upper>().solve<Eigen::OnTheRight>(end.V[bi]);
    setup_.blocks.push_back(std::move(blk));
    C_[bi] = prev.C_[bi] * L.triangularView<Eigen::Lower>();
    Eigen::MatrixXd Li = L.triangularView<Eigen::Lower>().solve(prev.Ci_[bi]);
    Ci_[bi] = std::move(Li);
  }
  if (ps.Qs.rows() > 0) {
    const Eigen::MatrixXd S = end.slack.cwiseInverse().asDiagonal() * ps.Qs;
    setup_.Qs = Rt.triangularView<Eigen::Upper>().solve<Eigen::OnTheRight>(S);
    const Eigen::Index nv = prev.slack_lo_.size();
    slack_lo_.resize(nv);
    slack_hi_.resize(nv);
    for (Eigen::Index i = 0; i < nv; ++i) {
      slack_lo_(i) = prev.slack_lo_(i) * end.slack(2 * i);
      slack_hi_(i) = prev.slack_hi_(i) * end.slack(2 * i + 1);
    }
  } else {
    slack_lo_.resize(0);
    slack_hi_.resize(0);
  }
  R_ = Rt * prev.R_.triangularView<Eigen::Upper>();
  R_ = R_.triangularView<Eigen::Upper>();
  cost_ = Rt.transpose().triangularView<Eigen::Lower>().solve(prev.cost_);
  setup_.cost = cost_;
  rebases_ = prev.rebases_ + 1;
  return cost_.allFinite() && R_.allFinite();
}

Eigen::VectorXd ScaledStage::Step(const Eigen::VectorXd& w) const {
  return R_.triangularView<Eigen::Upper>().solve(w);
}

double ScaledStage::MaxStep(const Eigen::VectorXd& d) const {
  double worst = 0.0;  // max over blocks of -lambda_min(smat(Q_b d))
  for (const StageBlock& blk : setup_.blocks) {
    const Eigen::MatrixXd D = Smat(blk.Q * d, blk.m);
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(D, Eigen::EigenvaluesOnly);
    worst = std::max(worst, -eig.eigenvalues()(0));
  }
  if (setup_.Qs.rows() > 0) worst = std::max(worst, -(setup_.Qs * d).minCoeff());
  return worst > 0.0 ? 1.0 / worst : 1e300;
}

Eigen::VectorXd ScaledStage::StepTranspose(const Eigen::VectorXd& e) const {
  return R_.transpose().triangularView<Eigen::Lower>().solve(e);
}

BarrierPoint ScaledStage::Advance(const BarrierPoint& base, const Eigen::VectorXd& w,
                                  const std::vector<Eigen::MatrixXd>& Zhat,
                                  const Eigen::VectorXd& zs_hat) const {
  BarrierPoint next;
  next.u = base.u + Step(w);
  const std::size_t nb = C_.size();
  next.G.resize(nb);
  next.Z.resize(nb);
  for (std::size_t bi = 0; bi < nb; ++bi) {
    const StageBlock& blk = setup_.blocks[bi];
    Eigen::MatrixXd Ghat = Smat(blk.Q * w, blk.m);
    Ghat.diagonal().array() += 1.0;
    const Eigen::MatrixXd G = C_[bi] * Ghat * C_[bi].transpose();
    next.G[bi] = 0.5 * (G + G.transpose());
    const Eigen::MatrixXd Z = Ci_[bi].transpose() * Zhat[bi] * Ci_[bi];
    next.Z[bi] = 0.5 * (Z + Z.transpose());
  }
  if (shape_->box < 1e19) {
    const Eigen::Index nv = slack_lo_.size();
    next.box_lower.resize(nv);
    next.box_upper.resize(nv);
    for (Eigen::Index i = 0; i < nv; ++i) {
      // The stage's scalar multipliers are s u (the slacks are scaled to 1).
      next.box_lower(i) = zs_hat(2 * i) / slack_lo_(i);
      next.box_upper(i) = zs_hat(2 * i + 1) / slack_hi_(i);
    }
  }
  return next;
}

}  // namespace lpv::ipopt_internal
