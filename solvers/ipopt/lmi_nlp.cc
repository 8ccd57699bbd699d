#include "solvers/ipopt/lmi_nlp.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <utility>

namespace lpv::ipopt_internal {
namespace {

bool AllFinite(const Ipopt::Number* v, Ipopt::Index n) {
  for (Ipopt::Index i = 0; i < n; ++i) {
    if (!std::isfinite(v[i])) return false;
  }
  return true;
}

/// Index of (r, c), r >= c, in a dense lower triangle of order n.
std::size_t LowerIndex(int r, int c) {
  return static_cast<std::size_t>(r) * static_cast<std::size_t>(r + 1) / 2 +
         static_cast<std::size_t>(c);
}

}  // namespace

LmiNlp::LmiNlp(NlpSetup setup) : s_(std::move(setup)) {
  const ReducedProblem& rp = *s_.reduced;
  col_of_var_.assign(static_cast<std::size_t>(rp.num_reduced), -1);
  for (std::size_t i = 0; i < s_.vars.size(); ++i) {
    col_of_var_[static_cast<std::size_t>(s_.vars[i])] = static_cast<int>(i);
  }
  n_ = static_cast<int>(s_.vars.size()) + (s_.with_t ? 1 : 0);
  const int t_col = s_.with_t ? n_ - 1 : -1;

  std::vector<char> hess_mask(LowerIndex(n_ - 1, n_ - 1) + 1, 0);
  for (int b : s_.blocks) {
    const ReducedBlock& rb = rp.blocks[static_cast<std::size_t>(b)];
    std::vector<int> cols;
    std::vector<int> terms;
    for (std::size_t t = 0; t < rb.vars.size(); ++t) {
      const int c = col_of_var_[static_cast<std::size_t>(rb.vars[t])];
      if (c < 0) continue;
      cols.push_back(c);
      terms.push_back(static_cast<int>(t));
    }
    if (s_.with_t) {
      cols.push_back(t_col);
      terms.push_back(-1);
    }
    const int size = static_cast<int>(rb.constant.rows());
    row_offset_.push_back(m_);
    jac_offset_.push_back(nnz_jac_);
    m_ += size;
    nnz_jac_ += size * static_cast<int>(cols.size());
    for (int a : cols) {
      for (int c : cols) {
        if (a >= c) hess_mask[LowerIndex(a, c)] = 1;
      }
    }
    columns_.push_back(std::move(cols));
    term_of_col_.push_back(std::move(terms));
  }
  hess_index_.assign(hess_mask.size(), -1);
  for (int r = 0; r < n_; ++r) {
    for (int c = 0; c <= r; ++c) {
      if (!hess_mask[LowerIndex(r, c)]) continue;
      hess_index_[LowerIndex(r, c)] = static_cast<int>(hess_row_.size());
      hess_row_.push_back(r);
      hess_col_.push_back(c);
    }
  }
  factors_.resize(s_.blocks.size());
  result_.z = s_.z_start;
}

Eigen::MatrixXd LmiNlp::BlockValue(int bi, const Ipopt::Number* x) const {
  const ReducedBlock& rb = s_.reduced->blocks[static_cast<std::size_t>(s_.blocks[bi])];
  Eigen::MatrixXd G = rb.constant;
  const auto& cols = columns_[static_cast<std::size_t>(bi)];
  const auto& terms = term_of_col_[static_cast<std::size_t>(bi)];
  for (std::size_t i = 0; i < cols.size(); ++i) {
    const double v = x[cols[i]];
    if (terms[i] < 0) {
      G.diagonal().array() -= v;
    } else if (v != 0.0) {
      G += v * rb.terms[static_cast<std::size_t>(terms[i])];
    }
  }
  // Scalars of the block that are not NLP variables keep their start value.
  for (std::size_t t = 0; t < rb.vars.size(); ++t) {
    const int j = rb.vars[t];
    if (col_of_var_[static_cast<std::size_t>(j)] < 0 && s_.z_start(j) != 0.0) {
      G += s_.z_start(j) * rb.terms[t];
    }
  }
  return G;
}

bool LmiNlp::Update(const Ipopt::Number* x, bool new_x) {
  if (!new_x && factors_valid_) return factors_ok_;
  factors_valid_ = true;
  factors_ok_ = true;
  for (std::size_t bi = 0; bi < s_.blocks.size(); ++bi) {
    if (!factors_[bi].Factor(BlockValue(static_cast<int>(bi), x))) {
      factors_ok_ = false;
      return false;
    }
  }
  if (s_.with_t) {
    const double t = x[n_ - 1];
    if (t > best_t_) {
      best_t_ = t;
      best_x_ = Eigen::Map<const Eigen::VectorXd>(x, n_);
    }
  }
  return true;
}

double LmiNlp::LinearObjective(const Ipopt::Number* x) const {
  if (s_.with_t) return -x[n_ - 1];
  double f = 0.0;
  for (std::size_t i = 0; i < s_.vars.size(); ++i) f += s_.reduced->cost(s_.vars[i]) * x[i];
  return f;
}

std::vector<Eigen::MatrixXd> LmiNlp::WhitenedTerms(int bi) const {
  const ReducedBlock& rb = s_.reduced->blocks[static_cast<std::size_t>(s_.blocks[bi])];
  const BlockFactor& f = factors_[static_cast<std::size_t>(bi)];
  const auto& terms = term_of_col_[static_cast<std::size_t>(bi)];
  std::vector<Eigen::MatrixXd> W;
  W.reserve(terms.size());
  for (int t : terms) {
    W.push_back(t < 0 ? f.WhitenedMinusIdentity()
                      : f.Whitened(rb.terms[static_cast<std::size_t>(t)]));
  }
  return W;
}

bool LmiNlp::get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac_g,
                          Ipopt::Index& nnz_h_lag, IndexStyleEnum& index_style) {
  n = n_;
  m = m_;
  nnz_jac_g = nnz_jac_;
  nnz_h_lag = static_cast<Ipopt::Index>(hess_row_.size());
  index_style = C_STYLE;
  return true;
}

bool LmiNlp::get_bounds_info(Ipopt::Index n, Ipopt::Number* x_l, Ipopt::Number* x_u,
                             Ipopt::Index m, Ipopt::Number* g_l, Ipopt::Number* g_u) {
  for (Ipopt::Index i = 0; i < n; ++i) {
    x_l[i] = -s_.box;
    x_u[i] = s_.box;
  }
  if (s_.with_t) {
    x_l[n - 1] = -2e19;
    x_u[n - 1] = 2e19;
  }
  for (Ipopt::Index i = 0; i < m; ++i) {
    g_l[i] = 0.0;
    g_u[i] = 2e19;
  }
  return true;
}

bool LmiNlp::get_starting_point(Ipopt::Index n, bool init_x, Ipopt::Number* x, bool init_z,
                                Ipopt::Number*, Ipopt::Number*, Ipopt::Index, bool init_lambda,
                                Ipopt::Number*) {
  if (!init_x || init_z || init_lambda) return false;
  for (std::size_t i = 0; i < s_.vars.size(); ++i) {
    x[i] = std::clamp(s_.z_start(s_.vars[i]), -s_.box, s_.box);
  }
  if (s_.with_t) x[n - 1] = s_.t_start;
  return true;
}

bool LmiNlp::eval_f(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number& obj) {
  obj = LinearObjective(x);
  return std::isfinite(obj);
}

bool LmiNlp::eval_grad_f(Ipopt::Index n, const Ipopt::Number*, bool, Ipopt::Number* grad) {
  for (Ipopt::Index i = 0; i < n; ++i) grad[i] = 0.0;
  if (s_.with_t) {
    grad[n - 1] = -1.0;
  } else {
    for (std::size_t i = 0; i < s_.vars.size(); ++i) grad[i] = s_.reduced->cost(s_.vars[i]);
  }
  return true;
}

bool LmiNlp::eval_g(Ipopt::Index, const Ipopt::Number* x, bool new_x, Ipopt::Index,
                    Ipopt::Number* g) {
  if (!Update(x, new_x)) return false;
  for (std::size_t bi = 0; bi < s_.blocks.size(); ++bi) {
    const Eigen::VectorXd& d = factors_[bi].pivots();
    for (Eigen::Index j = 0; j < d.size(); ++j) g[row_offset_[bi] + j] = d(j);
  }
  return AllFinite(g, m_);
}

bool LmiNlp::eval_jac_g(Ipopt::Index, const Ipopt::Number* x, bool new_x, Ipopt::Index,
                        Ipopt::Index, Ipopt::Index* i_row, Ipopt::Index* j_col,
                        Ipopt::Number* values) {
  if (values == nullptr) {
    for (std::size_t bi = 0; bi < s_.blocks.size(); ++bi) {
      const ReducedBlock& rb = s_.reduced->blocks[static_cast<std::size_t>(s_.blocks[bi])];
      const int size = static_cast<int>(rb.constant.rows());
      const auto& cols = columns_[bi];
      int e = jac_offset_[bi];
      for (int j = 0; j < size; ++j) {
        for (int c : cols) {
          i_row[e] = row_offset_[bi] + j;
          j_col[e] = c;
          ++e;
        }
      }
    }
    return true;
  }
  if (!Update(x, new_x)) return false;
  for (std::size_t bi = 0; bi < s_.blocks.size(); ++bi) {
    const ReducedBlock& rb = s_.reduced->blocks[static_cast<std::size_t>(s_.blocks[bi])];
    const int size = static_cast<int>(rb.constant.rows());
    const auto& terms = term_of_col_[bi];
    const int nc = static_cast<int>(terms.size());
    const Eigen::VectorXd& D = factors_[bi].pivots();
    for (int i = 0; i < nc; ++i) {
      // dD_j/dz = D_j W(j, j).
      const Eigen::VectorXd w =
          terms[static_cast<std::size_t>(i)] < 0
              ? factors_[bi].WhitenedDiagonalMinusIdentity()
              : factors_[bi].WhitenedDiagonal(
                    rb.terms[static_cast<std::size_t>(terms[static_cast<std::size_t>(i)])]);
      for (int j = 0; j < size; ++j) values[jac_offset_[bi] + j * nc + i] = D(j) * w(j);
    }
  }
  return AllFinite(values, nnz_jac_);
}

bool LmiNlp::eval_h(Ipopt::Index, const Ipopt::Number* x, bool new_x, Ipopt::Number,
                    Ipopt::Index, const Ipopt::Number* lambda, bool, Ipopt::Index nele_hess,
                    Ipopt::Index* i_row, Ipopt::Index* j_col, Ipopt::Number* values) {
  if (values == nullptr) {
    for (Ipopt::Index e = 0; e < nele_hess; ++e) {
      i_row[e] = hess_row_[static_cast<std::size_t>(e)];
      j_col[e] = hess_col_[static_cast<std::size_t>(e)];
    }
    return true;
  }
  for (Ipopt::Index e = 0; e < nele_hess; ++e) values[e] = 0.0;
  if (!Update(x, new_x)) return false;
  for (std::size_t bi = 0; bi < s_.blocks.size(); ++bi) {
    const std::vector<Eigen::MatrixXd> W = WhitenedTerms(static_cast<int>(bi));
    const int nc = static_cast<int>(W.size());
    if (nc == 0) continue;
    const int size = static_cast<int>(factors_[bi].pivots().size());
    // The objective is linear: the Hessian of the Lagrangian is
    // sum_j lambda_j d^2 D_j = sum_j (-2 lambda_j D_j) sum_{i<j} W_k(i,j) W_l(i,j).
    const int pairs = size * (size - 1) / 2;
    if (pairs == 0) continue;
    Eigen::MatrixXd V(pairs, nc);
    Eigen::VectorXd gamma(pairs);
    const Eigen::VectorXd& D = factors_[bi].pivots();
    int row = 0;
    for (int j = 1; j < size; ++j) {
      const double gj = -2.0 * lambda[row_offset_[bi] + j] * D(j);
      for (int i = 0; i < j; ++i) {
        for (int k = 0; k < nc; ++k) V(row, k) = W[static_cast<std::size_t>(k)](i, j);
        gamma(row) = gj;
        ++row;
      }
    }
    const Eigen::MatrixXd H = V.transpose() * (gamma.asDiagonal() * V);
    const auto& cols = columns_[bi];
    for (int a = 0; a < nc; ++a) {
      for (int c = 0; c < nc; ++c) {
        const int ra = cols[static_cast<std::size_t>(a)];
        const int rc = cols[static_cast<std::size_t>(c)];
        if (ra < rc) continue;
        values[hess_index_[LowerIndex(ra, rc)]] += H(a, c);
      }
    }
  }
  // Overflow (data near the double range) must reach Ipopt as an evaluation
  // error, not as inf in the KKT matrix (MUMPS 5.5 crashed on that).
  return AllFinite(values, nele_hess);
}

void LmiNlp::finalize_solution(Ipopt::SolverReturn status, Ipopt::Index n,
                               const Ipopt::Number* x, const Ipopt::Number*,
                               const Ipopt::Number*, Ipopt::Index, const Ipopt::Number*,
                               const Ipopt::Number* lambda, Ipopt::Number obj_value,
                               const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) {
  result_.ipopt_status = static_cast<int>(status);
  result_.have_final = true;
  const Ipopt::Number* xs = x;
  if (result_.early_stop && best_x_.size() == n) xs = best_x_.data();
  for (std::size_t i = 0; i < s_.vars.size(); ++i) result_.z(s_.vars[i]) = xs[i];
  result_.t = s_.with_t ? xs[n - 1] : 0.0;
  result_.objective = obj_value;
  const ReducedProblem& rp = *s_.reduced;
  result_.duals.assign(rp.blocks.size(), Eigen::MatrixXd());
  for (std::size_t b = 0; b < rp.blocks.size(); ++b) {
    const Eigen::Index size = rp.blocks[b].constant.rows();
    result_.duals[b] = Eigen::MatrixXd::Zero(size, size);
  }
  // Multipliers at the returned point (refactor: x may be a trial point).
  for (std::size_t bi = 0; bi < s_.blocks.size(); ++bi) {
    // At an optimum the active blocks are singular to roundoff (or by
    // Ipopt's bound relaxation slightly indefinite): the pivot gradients are
    // taken at G + delta I with the smallest delta = 1e-14 * 10^k * (1 +
    // |G|_max) that factors.
    BlockFactor f;
    const Eigen::MatrixXd G = BlockValue(static_cast<int>(bi), xs);
    const double g_scale = 1.0 + G.cwiseAbs().maxCoeff();
    bool factored = f.Factor(G);
    for (double delta = 1e-14 * g_scale; !factored && delta < 1e-4 * g_scale; delta *= 10.0) {
      factored = f.Factor(G + delta * Eigen::MatrixXd::Identity(G.rows(), G.cols()));
    }
    if (!factored) continue;
    const Eigen::MatrixXd& Ci = f.inverse_factor();
    // Z = sum_j (-lambda_j) grad_G D_j = C^{-T} diag(-lambda_j D_j) C^{-1}
    // (Ipopt's Lagrangian is f + lambda'g: lambda <= 0 for g >= 0).
    Eigen::VectorXd w(f.pivots().size());
    for (Eigen::Index j = 0; j < w.size(); ++j) {
      w(j) = -lambda[row_offset_[bi] + j] * f.pivots()(j);
    }
    const Eigen::MatrixXd Z = Ci.transpose() * w.asDiagonal() * Ci;
    result_.duals[static_cast<std::size_t>(s_.blocks[bi])] = 0.5 * (Z + Z.transpose());
  }
}

bool LmiNlp::intermediate_callback(Ipopt::AlgorithmMode, Ipopt::Index, Ipopt::Number,
                                   Ipopt::Number, Ipopt::Number, Ipopt::Number, Ipopt::Number,
                                   Ipopt::Number, Ipopt::Number, Ipopt::Number, Ipopt::Index,
                                   const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) {
  if (std::chrono::steady_clock::now() > s_.deadline) {
    result_.deadline_hit = true;
    return false;
  }
  if (s_.with_t && best_t_ >= s_.stop_t) {
    result_.early_stop = true;
    return false;
  }
  return true;
}

}  // namespace lpv::ipopt_internal
