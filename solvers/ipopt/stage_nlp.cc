#include "solvers/ipopt/stage_nlp.h"

#include <Eigen/Cholesky>
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace lpv::ipopt_internal {

StageNlp::StageNlp(const StageSetup& setup) : s_(setup) {
  L_.resize(s_.blocks.size());
  V_.resize(s_.blocks.size());
}

bool StageNlp::Factor(const Ipopt::Number* x, bool new_x) {
  // Ipopt passes new_x = true for the same point more than once (its
  // gradient-based scaling evaluates the start, then iteration 0 does it
  // again): the factors and whitened data of an equal point are kept
  // (rate n = 12, N = 10: 0.91 -> 0.87 s, docs/ipopt_backend.md).
  if (factored_ && (!new_x || std::equal(x, x + s_.n, x_.data()))) return factor_ok_;
  factored_ = true;
  factor_ok_ = false;
  whitened_ = false;
  hessian_valid_ = false;
  x_ = Eigen::Map<const Eigen::VectorXd>(x, s_.n);
  if (!x_.allFinite()) return false;
  for (std::size_t b = 0; b < s_.blocks.size(); ++b) {
    const StageBlock& blk = s_.blocks[b];
    Eigen::MatrixXd G = Smat(blk.Q * x_, blk.m);
    G.diagonal().array() += 1.0;
    Eigen::LLT<Eigen::MatrixXd> llt(G);
    if (llt.info() != Eigen::Success) return false;
    L_[b] = llt.matrixL();
    if (!(L_[b].diagonal().minCoeff() > 0.0) || !L_[b].allFinite()) return false;
  }
  if (s_.Qs.rows() > 0) {
    slack_ = (s_.Qs * x_).array() + 1.0;
    if (!(slack_.minCoeff() > 0.0) || !slack_.allFinite()) return false;
  }
  factor_ok_ = true;
  if (s_.t_direction.size() == s_.n) {
    const double t = s_.t_offset + s_.t_direction.dot(x_);
    if (t > best_t_) {
      best_t_ = t;
      best_x_ = x_;
    }
  }
  return true;
}

void StageNlp::Whiten() {
  if (whitened_) return;
  for (std::size_t b = 0; b < s_.blocks.size(); ++b) {
    const StageBlock& blk = s_.blocks[b];
    const Eigen::Index m = blk.m;
    const Eigen::Index n = s_.n;
    // [Q_1 ... Q_n] as m x (m n); Y = L^{-1} [Q_j]; W_j = L^{-1} Y_j'. With
    // the explicit L^{-1}, by two products (dense kernels, in the library's
    // vector units) instead of two triangular solves: Eigen's triangular
    // solve runs a scalar loop for m below its block size (m <= 48 here),
    // 25 % of synthesis n = 12, N = 2 in perf. Ghat = L L' is a stage's
    // block: I at its base, and the stage's iterates stay within Newton
    // steps of it, so L^{-1} is well-conditioned.
    linv_.setIdentity(m, m);
    L_[b].triangularView<Eigen::Lower>().solveInPlace(linv_);
    full_.resize(m, m * n);
    for (Eigen::Index j = 0; j < n; ++j) SmatInto(blk.Q.col(j).data(), m, full_.data() + j * m * m, m);
    half_.resize(m, m * n);
    half_.noalias() = linv_ * full_;
    for (Eigen::Index j = 0; j < n; ++j) {
      full_.middleCols(j * m, m) = half_.middleCols(j * m, m).transpose();
    }
    half_.noalias() = linv_ * full_;
    Eigen::MatrixXd& V = V_[b];
    V.resize(SvecSize(m), n);
    for (Eigen::Index j = 0; j < n; ++j) {
      // W_j is symmetric up to roundoff: svec of its symmetric part.
      SvecInto(half_.middleCols(j * m, m), V.col(j).data());
    }
  }
  whitened_ = true;
}

void StageNlp::Gradient(Eigen::VectorXd* g) const {
  *g = s_.cost;
  for (std::size_t b = 0; b < s_.blocks.size(); ++b) {
    const Eigen::Index m = s_.blocks[b].m;
    const Eigen::MatrixXd& V = V_[b];
    // d(-log det)/dw_j = -tr W_j.
    for (Eigen::Index i = 0; i < m; ++i) *g -= V.row(SvecDiagonal(i, m)).transpose();
  }
  if (s_.Qs.rows() > 0) *g -= s_.Qs.transpose() * slack_.cwiseInverse();
}

void StageNlp::Hessian(Eigen::MatrixXd* H) const {
  H->setZero(s_.n, s_.n);
  for (std::size_t b = 0; b < s_.blocks.size(); ++b) {
    H->selfadjointView<Eigen::Lower>().rankUpdate(V_[b].transpose());
  }
  if (s_.Qs.rows() > 0) {
    const Eigen::MatrixXd S = slack_.cwiseInverse().asDiagonal() * s_.Qs;
    H->selfadjointView<Eigen::Lower>().rankUpdate(S.transpose());
  }
}

bool StageNlp::Step(const Eigen::MatrixXd& H, const Eigen::VectorXd& g, Eigen::VectorXd* step) {
  const Eigen::LLT<Eigen::MatrixXd> llt(H.selfadjointView<Eigen::Lower>());
  if (llt.info() != Eigen::Success) return false;
  *step = -llt.solve(g);
  return step->allFinite();
}

void StageNlp::TakeEnd(StageEnd* end) {
  *end = StageEnd();
  if (!result_.have_final || !factored_ || !factor_ok_ || !whitened_ || !hessian_valid_ ||
      x_.size() != result_.w.size() || x_ != result_.w) {
    return;
  }
  end->L = std::move(L_);
  end->V = std::move(V_);
  end->slack = std::move(slack_);
  end->H = std::move(hessian_);
  end->valid = true;
  // Sized again, so that an evaluation after this (none is made) fails in
  // Factor's checks instead of indexing moved-from vectors.
  L_.assign(s_.blocks.size(), Eigen::MatrixXd());
  V_.assign(s_.blocks.size(), Eigen::MatrixXd());
  factored_ = false;
  whitened_ = false;
  hessian_valid_ = false;
}

bool StageNlp::get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac_g,
                            Ipopt::Index& nnz_h_lag, IndexStyleEnum& index_style) {
  n = static_cast<Ipopt::Index>(s_.n);
  m = 0;
  nnz_jac_g = 0;
  nnz_h_lag = static_cast<Ipopt::Index>(s_.n * (s_.n + 1) / 2);
  index_style = C_STYLE;
  return true;
}

bool StageNlp::get_bounds_info(Ipopt::Index n, Ipopt::Number* x_l, Ipopt::Number* x_u,
                               Ipopt::Index, Ipopt::Number*, Ipopt::Number*) {
  for (Ipopt::Index i = 0; i < n; ++i) {
    x_l[i] = -2e19;
    x_u[i] = 2e19;
  }
  return true;
}

bool StageNlp::get_starting_point(Ipopt::Index n, bool init_x, Ipopt::Number* x, bool init_z,
                                  Ipopt::Number*, Ipopt::Number*, Ipopt::Index,
                                  bool init_lambda, Ipopt::Number*) {
  if (!init_x || init_z || init_lambda) return false;
  for (Ipopt::Index i = 0; i < n; ++i) x[i] = s_.w_start.size() == n ? s_.w_start(i) : 0.0;
  return true;
}

bool StageNlp::eval_f(Ipopt::Index, const Ipopt::Number* x, bool new_x, Ipopt::Number& obj) {
  if (!Factor(x, new_x)) return false;
  double f = s_.cost.dot(x_);
  for (const Eigen::MatrixXd& L : L_) f -= 2.0 * L.diagonal().array().log().sum();
  if (s_.Qs.rows() > 0) f -= slack_.array().log().sum();
  obj = f;
  return std::isfinite(f);
}

bool StageNlp::eval_grad_f(Ipopt::Index n, const Ipopt::Number* x, bool new_x,
                           Ipopt::Number* grad) {
  if (!Factor(x, new_x)) return false;
  Whiten();
  Eigen::VectorXd g;
  Gradient(&g);
  if (!g.allFinite()) return false;
  std::copy(g.data(), g.data() + n, grad);
  return true;
}

bool StageNlp::eval_g(Ipopt::Index, const Ipopt::Number*, bool, Ipopt::Index, Ipopt::Number*) {
  return true;
}

bool StageNlp::eval_jac_g(Ipopt::Index, const Ipopt::Number*, bool, Ipopt::Index, Ipopt::Index,
                          Ipopt::Index*, Ipopt::Index*, Ipopt::Number*) {
  return true;
}

bool StageNlp::eval_h(Ipopt::Index n, const Ipopt::Number* x, bool new_x,
                      Ipopt::Number obj_factor, Ipopt::Index, const Ipopt::Number*, bool,
                      Ipopt::Index, Ipopt::Index* i_row, Ipopt::Index* j_col,
                      Ipopt::Number* values) {
  if (values == nullptr) {
    Ipopt::Index e = 0;
    for (Ipopt::Index r = 0; r < n; ++r) {
      for (Ipopt::Index c = 0; c <= r; ++c) {
        i_row[e] = r;
        j_col[e] = c;
        ++e;
      }
    }
    return true;
  }
  if (!Factor(x, new_x)) return false;
  const Eigen::MatrixXd& H = CurrentHessian();
  if (!H.allFinite()) return false;
  Ipopt::Index e = 0;
  for (Ipopt::Index r = 0; r < n; ++r) {
    for (Ipopt::Index c = 0; c <= r; ++c) values[e++] = obj_factor * H(r, c);
  }
  return true;
}

const Eigen::MatrixXd& StageNlp::CurrentHessian() {
  if (!hessian_valid_) {
    Whiten();
    Hessian(&hessian_);
    hessian_valid_ = true;
  }
  return hessian_;
}

void StageNlp::finalize_solution(Ipopt::SolverReturn, Ipopt::Index, const Ipopt::Number* x,
                                 const Ipopt::Number*, const Ipopt::Number*, Ipopt::Index,
                                 const Ipopt::Number*, const Ipopt::Number*, Ipopt::Number,
                                 const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) {
  // A point with t >= stop_t may have been evaluated after the last callback.
  if (s_.t_direction.size() == s_.n && best_t_ >= s_.stop_t) result_.early_stop = true;
  const Ipopt::Number* xs = x;
  if (result_.early_stop && best_x_.size() == s_.n) xs = best_x_.data();
  // Usually xs is the last factored point (the centring stop's): Factor
  // keeps its factors and Hessian.
  if (!Factor(xs, true)) return;  // the iterates are inside; x is one of them
  result_.have_final = true;
  result_.w = x_;
  result_.t = s_.t_direction.size() == s_.n ? s_.t_offset + s_.t_direction.dot(x_) : 0.0;
  Whiten();
  Eigen::VectorXd g;
  Gradient(&g);
  const Eigen::MatrixXd& H = CurrentHessian();
  Eigen::VectorXd step;
  const bool have_step = Step(H, g, &step);
  if (have_step) result_.decrement = std::sqrt(std::max(0.0, -g.dot(step)));
  double gap = 0.0;
  result_.Z.resize(s_.blocks.size());
  for (std::size_t b = 0; b < s_.blocks.size(); ++b) {
    const StageBlock& blk = s_.blocks[b];
    Eigen::MatrixXd Li = Eigen::MatrixXd::Identity(blk.m, blk.m);
    L_[b].triangularView<Eigen::Lower>().solveInPlace(Li);
    const Eigen::MatrixXd Ginv = Li.transpose() * Li;
    if (!have_step) {
      result_.Z[b] = Ginv;
      continue;
    }
    const Eigen::MatrixXd dG = Smat(blk.Q * step, blk.m);
    const Eigen::MatrixXd GdG = Ginv * dG;
    const Eigen::MatrixXd Z = Ginv - GdG * Ginv;
    result_.Z[b] = 0.5 * (Z + Z.transpose());
    gap += static_cast<double>(blk.m) - GdG.trace();
  }
  if (s_.Qs.rows() > 0) {
    if (have_step) {
      const Eigen::VectorXd ds = s_.Qs * step;
      const Eigen::VectorXd r = ds.cwiseQuotient(slack_);
      result_.zs = (Eigen::VectorXd::Ones(r.size()) - r).cwiseQuotient(slack_);
      result_.gap_scalars = (1.0 - r.array()).sum();
      gap += result_.gap_scalars;
    } else {
      result_.zs = slack_.cwiseInverse();
    }
  }
  result_.duals_exact = have_step;
  if (have_step && result_.decrement < 1.0 && std::isfinite(gap)) result_.gap = gap;
  // The centring stop saw the last factored point; Ipopt may return another
  // (after a watchdog restore): the flag holds only if x itself is centred.
  result_.centred = result_.centred && result_.decrement <= s_.decrement_stop;
}

bool StageNlp::intermediate_callback(Ipopt::AlgorithmMode, Ipopt::Index, Ipopt::Number,
                                     Ipopt::Number, Ipopt::Number, Ipopt::Number,
                                     Ipopt::Number, Ipopt::Number, Ipopt::Number,
                                     Ipopt::Number, Ipopt::Index, const Ipopt::IpoptData*,
                                     Ipopt::IpoptCalculatedQuantities*) {
  if (std::chrono::steady_clock::now() > s_.deadline) {
    result_.deadline_hit = true;
    return false;
  }
  if (s_.t_direction.size() == s_.n && best_t_ >= s_.stop_t) {
    result_.early_stop = true;
    return false;
  }
  // Newton decrement at the current iterate: Ipopt's last evaluation before
  // this callback is the gradient at the accepted point (the factors are
  // cached for it), and eval_h at the same point reuses the Hessian.
  if (factored_ && factor_ok_) {
    const Eigen::MatrixXd& H = CurrentHessian();
    Eigen::VectorXd g;
    Gradient(&g);
    Eigen::VectorXd step;
    if (Step(H, g, &step) && std::sqrt(std::max(0.0, -g.dot(step))) <= s_.decrement_stop) {
      result_.centred = true;
      return false;
    }
  }
  return true;
}

}  // namespace lpv::ipopt_internal
