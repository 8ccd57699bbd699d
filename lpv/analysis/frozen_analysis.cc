#include "lpv/analysis/frozen_analysis.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>

#include "lpv/analysis/lyapunov_lmi.h"

namespace lpv {

namespace {

constexpr std::size_t kMaxUnstableReported = 16;

// Accumulates the worst points of a dense set.
class FrozenAccumulator {
 public:
  explicit FrozenAccumulator(FrozenAnalysis* result) : result_(result) {
    result_->stable = true;
    result_->worst_abscissa.spectral_abscissa = -std::numeric_limits<double>::infinity();
    result_->worst_damping.min_damping = std::numeric_limits<double>::infinity();
  }
  void Add(const FrozenPointReport& report) {
    ++result_->points;
    if (report.spectral_abscissa > result_->worst_abscissa.spectral_abscissa) {
      result_->worst_abscissa = report;
    }
    if (report.min_damping < result_->worst_damping.min_damping) result_->worst_damping = report;
    if (!(report.spectral_abscissa < 0.0)) {
      result_->stable = false;
      ++result_->unstable_points;
      if (result_->unstable.size() < kMaxUnstableReported) result_->unstable.push_back(report);
    }
  }

 private:
  FrozenAnalysis* result_;
};

std::vector<double> Refine(const std::vector<double>& nodes, int subdivisions) {
  std::vector<double> points;
  for (std::size_t k = 0; k + 1 < nodes.size(); ++k) {
    for (int s = 0; s < subdivisions; ++s) {
      points.push_back(nodes[k] + (nodes[k + 1] - nodes[k]) * s / subdivisions);
    }
  }
  points.push_back(nodes.back());
  return points;
}

long ProductSize(const std::vector<std::vector<double>>& axes) {
  long size = 1;
  for (const auto& axis : axes) {
    size *= static_cast<long>(axis.size());
    if (size > (1L << 40)) return size;
  }
  return size;
}

// Calls visit(point) for every point of the product of the axes, row-major.
void ForEachPoint(const std::vector<std::vector<double>>& axes,
                  const std::function<void(const Eigen::VectorXd&)>& visit) {
  const std::size_t d = axes.size();
  std::vector<std::size_t> index(d, 0);
  Eigen::VectorXd rho(static_cast<Eigen::Index>(d));
  while (true) {
    for (std::size_t i = 0; i < d; ++i) rho(static_cast<Eigen::Index>(i)) = axes[i][index[i]];
    visit(rho);
    std::size_t i = d;
    while (i > 0) {
      --i;
      if (++index[i] < axes[i].size()) break;
      index[i] = 0;
      if (i == 0) return;
    }
    if (d == 0) return;
  }
}

void CheckOptions(const FrozenAnalysisOptions& options) {
  if (options.subdivisions < 1 || options.max_points < 1) {
    throw std::invalid_argument("frozen analysis: subdivisions and max_points must be >= 1");
  }
}

}  // namespace

std::vector<Mode> Modes(const Eigen::MatrixXd& A) {
  if (A.rows() != A.cols() || A.rows() == 0) {
    throw std::invalid_argument("Modes: A must be square and non-empty");
  }
  if (!A.allFinite()) throw std::invalid_argument("Modes: A has a non-finite entry");
  Eigen::EigenSolver<Eigen::MatrixXd> eig(A, false);
  std::vector<Mode> modes;
  for (Eigen::Index k = 0; k < A.rows(); ++k) {
    Mode m;
    m.eigenvalue = eig.eigenvalues()(k);
    m.natural_frequency = std::abs(m.eigenvalue);
    m.damping = m.natural_frequency > 0.0 ? -m.eigenvalue.real() / m.natural_frequency : 0.0;
    modes.push_back(m);
  }
  std::sort(modes.begin(), modes.end(), [](const Mode& a, const Mode& b) {
    if (a.eigenvalue.real() != b.eigenvalue.real()) return a.eigenvalue.real() > b.eigenvalue.real();
    return a.eigenvalue.imag() < b.eigenvalue.imag();
  });
  return modes;
}

FrozenPointReport AnalysePoint(const Eigen::MatrixXd& A, Eigen::VectorXd rho, std::string label) {
  FrozenPointReport report;
  report.rho = std::move(rho);
  report.label = std::move(label);
  report.modes = Modes(A);
  report.spectral_abscissa = report.modes.front().eigenvalue.real();
  report.min_damping = std::numeric_limits<double>::infinity();
  for (const Mode& m : report.modes) report.min_damping = std::min(report.min_damping, m.damping);
  return report;
}

std::vector<Eigen::VectorXd> DenseFrozenPoints(const std::vector<std::vector<double>>& nodes,
                                               const FrozenAnalysisOptions& options, int* used) {
  CheckOptions(options);
  for (const auto& axis : nodes) {
    if (axis.empty() || !std::is_sorted(axis.begin(), axis.end())) {
      throw std::invalid_argument("frozen analysis: every node axis must be non-empty and increasing");
    }
  }
  int subdivisions = options.subdivisions;
  std::vector<std::vector<double>> dense;
  while (true) {
    dense.clear();
    for (const auto& axis : nodes) dense.push_back(Refine(axis, subdivisions));
    if (subdivisions == 1 || ProductSize(dense) <= options.max_points) break;
    subdivisions = std::max(1, subdivisions / 2);
  }
  if (used != nullptr) *used = subdivisions;
  std::vector<Eigen::VectorXd> points;
  ForEachPoint(dense, [&](const Eigen::VectorXd& rho) { points.push_back(rho); });
  return points;
}

FrozenAnalysis AnalyseFrozen(const MatrixFunction& A, const std::vector<std::vector<double>>& nodes,
                             const std::vector<std::string>& names,
                             const FrozenAnalysisOptions& options) {
  if (nodes.size() != A.dims()) {
    throw std::invalid_argument("AnalyseFrozen: " + std::to_string(nodes.size()) +
                                " node axes for a function of " + std::to_string(A.dims()) +
                                " parameters");
  }
  FrozenAnalysis result;
  const std::vector<Eigen::VectorXd> dense = DenseFrozenPoints(nodes, options, &result.subdivisions);
  FrozenAccumulator accumulator(&result);
  for (const Eigen::VectorXd& rho : dense) {
    accumulator.Add(AnalysePoint(A.Evaluate(rho), rho, PointLabel(names, rho)));
  }
  ForEachPoint(nodes, [&](const Eigen::VectorXd& rho) {
    result.nodes.push_back(AnalysePoint(A.Evaluate(rho), rho, PointLabel(names, rho)));
  });
  return result;
}

FrozenAnalysis AnalyseFrozenPolytope(const std::vector<Eigen::MatrixXd>& vertices,
                                     const FrozenAnalysisOptions& options) {
  CheckOptions(options);
  if (vertices.empty()) throw std::invalid_argument("AnalyseFrozenPolytope: no vertices");
  const std::size_t nv = vertices.size();
  FrozenAnalysis result;
  // Lattice size binom(q + N - 1, N - 1); reduce q until it fits.
  auto lattice_size = [nv](int q) {
    double size = 1.0;
    for (int k = 1; k <= q; ++k) size = size * static_cast<double>(nv - 1 + static_cast<std::size_t>(k)) / k;
    return size;
  };
  int q = options.subdivisions;
  while (q > 1 && lattice_size(q) > static_cast<double>(options.max_points)) q = std::max(1, q / 2);
  result.subdivisions = q;
  FrozenAccumulator accumulator(&result);
  auto vertex_point = [&](std::size_t i) {
    FrozenPointReport p = AnalysePoint(vertices[i], Eigen::VectorXd(), "vertex " + std::to_string(i + 1));
    p.weights = {{static_cast<int>(i), 1.0}};
    return p;
  };
  if (q == 1) {
    for (std::size_t i = 0; i < nv; ++i) accumulator.Add(vertex_point(i));
  } else {
    // The lattice points as multisets i_1 <= ... <= i_q of vertex indices:
    // alpha_i = (multiplicity of i) / q.
    std::vector<std::size_t> index(static_cast<std::size_t>(q), 0);
    while (true) {
      Eigen::MatrixXd a = Eigen::MatrixXd::Zero(vertices[0].rows(), vertices[0].cols());
      std::vector<std::pair<int, double>> weights;
      std::string label = "alpha=(";
      for (std::size_t k = 0; k < index.size();) {
        std::size_t count = 1;
        while (k + count < index.size() && index[k + count] == index[k]) ++count;
        a += (static_cast<double>(count) / q) * vertices[index[k]];
        weights.emplace_back(static_cast<int>(index[k]), static_cast<double>(count) / q);
        label += (k ? ", " : "") + std::to_string(index[k] + 1) + ": " + std::to_string(count) + "/" + std::to_string(q);
        k += count;
      }
      FrozenPointReport p = AnalysePoint(a, Eigen::VectorXd(), label + ")");
      p.weights = std::move(weights);
      accumulator.Add(std::move(p));
      // Next multiset: the rightmost index below nv - 1 steps up, and every
      // index after it takes its value.
      std::size_t k = index.size();
      while (k > 0 && index[k - 1] == nv - 1) --k;
      if (k == 0) break;
      const std::size_t v = index[k - 1] + 1;
      for (std::size_t t = k - 1; t < index.size(); ++t) index[t] = v;
    }
  }
  for (std::size_t i = 0; i < nv; ++i) result.nodes.push_back(vertex_point(i));
  return result;
}

}  // namespace lpv
