#include "lpv/lmi/reduced_problem.h"

#include <Eigen/Dense>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace lpv {

Eigen::VectorXd ReducedProblem::Expand(const Eigen::VectorXd& z) const {
  if (T.size() == 0) return x0 + z;
  return x0 + T * z;
}

Eigen::MatrixXd ReducedProblem::BlockValue(int b, const Eigen::VectorXd& z) const {
  const ReducedBlock& rb = blocks[static_cast<std::size_t>(b)];
  Eigen::MatrixXd G = rb.constant;
  for (std::size_t t = 0; t < rb.vars.size(); ++t) G += z(rb.vars[t]) * rb.terms[t];
  return G;
}

Eigen::VectorXd ReducedProblem::EqualityDuals(const LmiProblem& problem,
                                              const std::vector<Eigen::MatrixXd>& Z) const {
  if (eq_range.size() == 0 || Z.size() != problem.lmis().size()) return Eigen::VectorXd();
  // Stationarity in x: E'lambda = g; g lies in the range of E' at a KKT
  // point (its null-space part is the reduced stationarity), so
  // lambda = pinv(E') g.
  Eigen::VectorXd g = -problem.objective();
  for (std::size_t b = 0; b < problem.lmis().size(); ++b) {
    const AffineCoefficients co = problem.Coefficients(problem.lmis()[b].F);
    for (std::size_t s = 0; s < co.scalars.size(); ++s) {
      g(co.scalars[s]) += co.terms[s].cwiseProduct(Z[b].sparseView()).sum();
    }
  }
  return eq_range * (eq_inv_sigma.asDiagonal() * (eq_corange.transpose() * g));
}

ReducedProblem ReduceProblem(const LmiProblem& problem) {
  ReducedProblem r;
  const int nx = problem.num_scalars();
  r.num_scalars = nx;
  r.num_reduced = nx;
  r.x0 = Eigen::VectorXd::Zero(nx);

  const LinearEqualities eq_rows = problem.EqualityRows();
  if (eq_rows.b.size() > 0) {
    const Eigen::MatrixXd E(eq_rows.A);
    const Eigen::VectorXd& e = eq_rows.b;
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(E, Eigen::ComputeThinU | Eigen::ComputeFullV);
    const Eigen::VectorXd& s = svd.singularValues();
    // Rank threshold: singular values below max(rows, cols) * eps * s_max
    // are roundoff (LAPACK's default for rank decisions).
    const double threshold = s.size() > 0 ? static_cast<double>(std::max(E.rows(), E.cols())) *
                                                std::numeric_limits<double>::epsilon() * s(0)
                                          : 0.0;
    int rank = 0;
    while (rank < s.size() && s(rank) > threshold) ++rank;
    const Eigen::MatrixXd& V = svd.matrixV();
    const Eigen::MatrixXd& U = svd.matrixU();
    r.x0 = -V.leftCols(rank) *
           (s.head(rank).cwiseInverse().asDiagonal() * (U.leftCols(rank).transpose() * e));
    r.equality_residual = (E * r.x0 + e).norm();
    // Consistency: the residual of the least-norm solution is roundoff
    // (relative 1e-9) unless the equalities contradict each other.
    const double scale = std::max({1.0, e.norm(), (s.size() > 0 ? s(0) : 0.0) * r.x0.norm()});
    if (r.equality_residual > 1e-9 * scale) {
      r.equalities_consistent = false;
      return r;
    }
    r.num_reduced = nx - rank;
    r.T = V.rightCols(r.num_reduced);
    r.eq_range = U.leftCols(rank);
    r.eq_corange = V.leftCols(rank);
    r.eq_inv_sigma = s.head(rank).cwiseInverse();
  }

  const int m = r.num_reduced;
  r.used.assign(static_cast<std::size_t>(m), false);
  r.blocks.reserve(problem.lmis().size());
  for (const LmiConstraint& lmi : problem.lmis()) {
    const AffineCoefficients co = problem.Coefficients(lmi.F);
    const Eigen::Index size = co.constant.rows();
    ReducedBlock rb;
    rb.constant = co.constant - lmi.margin * Eigen::MatrixXd::Identity(size, size);
    if (r.T.size() == 0) {
      for (std::size_t s = 0; s < co.scalars.size(); ++s) {
        Eigen::SparseMatrix<double> g = co.terms[s];
        g.prune(0.0);
        if (g.nonZeros() == 0) continue;
        rb.vars.push_back(co.scalars[s]);
        rb.terms.push_back(std::move(g));
      }
    } else {
      for (std::size_t s = 0; s < co.scalars.size(); ++s) {
        rb.constant += r.x0(co.scalars[s]) * Eigen::MatrixXd(co.terms[s]);
      }
      for (int j = 0; j < m; ++j) {
        Eigen::MatrixXd g = Eigen::MatrixXd::Zero(size, size);
        for (std::size_t s = 0; s < co.scalars.size(); ++s) {
          const double w = r.T(co.scalars[s], j);
          if (w != 0.0) g += w * Eigen::MatrixXd(co.terms[s]);
        }
        const double gmax = g.size() > 0 ? g.cwiseAbs().maxCoeff() : 0.0;
        if (gmax == 0.0) continue;
        // Entries below 1e-14 of the largest are roundoff of the change of
        // variables (T is orthonormal, so exact zeros come out ~1e-17).
        g = g.unaryExpr([gmax](double v) { return std::abs(v) < 1e-14 * gmax ? 0.0 : v; });
        rb.vars.push_back(j);
        rb.terms.push_back(g.sparseView());
      }
    }
    for (int j : rb.vars) r.used[static_cast<std::size_t>(j)] = true;
    r.blocks.push_back(std::move(rb));
  }

  const Eigen::VectorXd& c = problem.objective();
  r.cost = r.T.size() == 0 ? c : Eigen::VectorXd(r.T.transpose() * c);
  r.cost_offset = problem.objective_constant() + c.dot(r.x0);
  return r;
}

}  // namespace lpv
