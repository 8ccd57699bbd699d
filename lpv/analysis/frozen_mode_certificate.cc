#include "lpv/analysis/frozen_mode_certificate.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>

namespace lpv {

namespace {

// mu_r >= 0 with sum mu_r = 1 and sum mu_r nu_r = 0, for rate vertices that
// are the corners of a box containing 0 (a product over the coordinates of
// two values lo_j <= 0 <= hi_j, or one value 0); nullopt otherwise.
std::optional<Eigen::VectorXd> RateWeights(const std::vector<Eigen::VectorXd>& vertices) {
  const std::size_t count = vertices.size();
  if (count == 0) return std::nullopt;
  const Eigen::Index d = vertices.front().size();
  Eigen::VectorXd lo = vertices.front(), hi = vertices.front();
  for (const Eigen::VectorXd& v : vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  if ((lo.array() > 0.0).any() || (hi.array() < 0.0).any()) return std::nullopt;
  Eigen::VectorXd mu(static_cast<Eigen::Index>(count));
  for (std::size_t r = 0; r < count; ++r) {
    double w = 1.0;
    for (Eigen::Index j = 0; j < d; ++j) {
      if (hi(j) == lo(j)) continue;
      const double p = -lo(j) / (hi(j) - lo(j));  // weight of hi_j: p hi + (1 - p) lo = 0
      const double x = vertices[r](j);
      w *= x == hi(j) ? p : x == lo(j) ? 1.0 - p : 0.0;
    }
    mu(static_cast<Eigen::Index>(r)) = w;
  }
  const double total = mu.sum();
  if (!(total > 0.0)) return std::nullopt;
  mu /= total;
  Eigen::VectorXd mean = Eigen::VectorXd::Zero(d);
  double scale = 0.0;
  for (std::size_t r = 0; r < count; ++r) {
    mean += mu(static_cast<Eigen::Index>(r)) * vertices[r];
    scale = std::max(scale, vertices[r].lpNorm<Eigen::Infinity>());
  }
  if (mean.lpNorm<Eigen::Infinity>() > 1e-12 * std::max(scale, 1.0)) return std::nullopt;
  return mu;
}

}  // namespace

std::optional<std::vector<Eigen::MatrixXd>> FrozenModeCertificate(const MatrixFunction& A, const LyapunovBasis& basis,
                                                                  const std::vector<Eigen::VectorXd>& samples,
                                                                  const std::vector<Eigen::VectorXd>& rate_vertices,
                                                                  double decay) {
  if (samples.empty() || rate_vertices.empty() || A.rows() != A.cols()) return std::nullopt;
  const Eigen::Index n = A.rows();
  std::size_t worst = 0;
  double abscissa = -std::numeric_limits<double>::infinity();
  Eigen::MatrixXd W;
  for (std::size_t s = 0; s < samples.size(); ++s) {
    const Eigen::MatrixXd a = A.Evaluate(samples[s]);
    if (!a.allFinite()) return std::nullopt;
    Eigen::EigenSolver<Eigen::MatrixXd> eig(a);
    if (eig.info() != Eigen::Success) continue;
    Eigen::Index top = 0;
    const double here = eig.eigenvalues().real().maxCoeff(&top);
    if (here > abscissa) {
      abscissa = here;
      worst = s;
      const Eigen::VectorXcd v = eig.eigenvectors().col(top).normalized();
      W = v.real() * v.real().transpose() + v.imag() * v.imag().transpose();
    }
  }
  if (!(abscissa + decay >= 0.0) || W.rows() != n) return std::nullopt;
  const std::optional<Eigen::VectorXd> mu = RateWeights(rate_vertices);
  if (!mu) return std::nullopt;
  // The blocks in BuildLyapunovLmi's order (lyapunov_lmi.h): a constant
  // basis has one "P >= I", then "lyapunov at s, rate r" for every s, r;
  // otherwise "P >= I at s" for every s first.
  const bool constant = basis.size() == 1;
  const std::size_t S = samples.size(), R = rate_vertices.size();
  const std::size_t bounds = constant ? 1 : S;
  std::vector<Eigen::MatrixXd> Z(bounds + S * R, Eigen::MatrixXd::Zero(n, n));
  Z[constant ? 0 : worst] = 2.0 * std::max(0.0, abscissa + decay) * W;
  for (std::size_t r = 0; r < R; ++r) Z[bounds + worst * R + r] = (*mu)(static_cast<Eigen::Index>(r)) * W;
  return Z;
}

}  // namespace lpv
