// Frozen-point analysis (§6.3, §9.1): the modes of dx/dt = A(rho) x with rho
// held fixed, at the nodes and on a dense off-grid set. Frozen stability
// everywhere is necessary for stability of the scheduled loop, not
// sufficient (§6.3): a report says which points are worst, and a frozen
// instability anywhere is reported as such.
#ifndef LPV_ANALYSIS_FROZEN_ANALYSIS_H_
#define LPV_ANALYSIS_FROZEN_ANALYSIS_H_

#include <Eigen/Core>
#include <complex>
#include <string>
#include <utility>
#include <vector>

#include "lpv/analysis/matrix_function.h"

namespace lpv {

/// One eigenvalue of a frozen A with its damping and natural frequency.
struct Mode {
  std::complex<double> eigenvalue;  ///< [1/s]
  /// zeta = -Re(lambda) / |lambda| (1 for a stable real pole, negative for
  /// an unstable one; 0 for lambda = 0).
  double damping = 0.0;
  /// omega_n = |lambda| [rad/s].
  double natural_frequency = 0.0;
};

/// The modes of a square matrix A (n entries), sorted by decreasing real
/// part (ties: increasing imaginary part). std::invalid_argument for a
/// non-square or non-finite A.
std::vector<Mode> Modes(const Eigen::MatrixXd& A);

/// The frozen analysis of one point.
struct FrozenPointReport {
  Eigen::VectorXd rho;  ///< parameter values (empty for a point of a polytope)
  /// A point of a polytope: its non-zero simplex weights (vertex index from
  /// 0, weight), so that a point of a 3000-vertex polytope costs its support
  /// only.
  std::vector<std::pair<int, double>> weights;
  std::string label;    ///< "rho=0.5", "(airspeed=40, altitude=3000)", "vertex 2"
  std::vector<Mode> modes;
  /// max Re(lambda) [1/s]: < 0 iff the frozen system is stable.
  double spectral_abscissa = 0.0;
  /// Smallest damping ratio over the modes.
  double min_damping = 0.0;
};

FrozenPointReport AnalysePoint(const Eigen::MatrixXd& A, Eigen::VectorXd rho, std::string label);

/// Options of the dense frozen check.
struct FrozenAnalysisOptions {
  /// Each interval between consecutive nodes is split into this many equal
  /// parts (>= 1); the points of the dense set are the product of the
  /// refined axes.
  int subdivisions = 8;
  /// Largest number of dense points (the subdivision is reduced to stay
  /// below it; at least the nodes are kept).
  long max_points = 20000;
};

/// Result of the dense frozen check.
struct FrozenAnalysis {
  bool stable = false;  ///< every point's spectral abscissa < 0
  long points = 0;      ///< points examined (nodes included)
  int subdivisions = 0; ///< the subdivision used
  /// At the nodes (the product of the node axes), in row-major order.
  std::vector<FrozenPointReport> nodes;
  /// Largest spectral abscissa over the dense set, and the point.
  FrozenPointReport worst_abscissa;
  /// Smallest damping over the dense set, and the point.
  FrozenPointReport worst_damping;
  /// Dense points where the frozen system is not stable (at most 16).
  std::vector<FrozenPointReport> unstable;
  /// How many dense points are not stable (all of them, not only those
  /// listed in `unstable`).
  long unstable_points = 0;
};

/// The dense set of AnalyseFrozen: the product of the node axes with each
/// interval split into `subdivisions` equal parts (halved until the product
/// has at most max_points points; at least the nodes); row-major, first
/// axis slowest. *used (when not null) receives the subdivision used.
/// std::invalid_argument for an empty or decreasing axis or bad options.
std::vector<Eigen::VectorXd> DenseFrozenPoints(const std::vector<std::vector<double>>& nodes,
                                               const FrozenAnalysisOptions& options, int* used = nullptr);

/// The dense frozen check of A over the product of `nodes` (per axis,
/// increasing, at least one point; A.dims() axes), each interval subdivided.
/// `names` label the points (parameter names; may be empty).
/// std::invalid_argument for inconsistent sizes or options.
FrozenAnalysis AnalyseFrozen(const MatrixFunction& A, const std::vector<std::vector<double>>& nodes,
                             const std::vector<std::string>& names,
                             const FrozenAnalysisOptions& options = {});

/// The frozen check of a polytope sum_i alpha_i A_i over the simplex: the
/// vertices ("vertex i", 1-based) and every point of the simplex lattice
/// alpha = k / q (k_i integers summing to q = subdivisions, reduced to stay
/// within max_points), labelled by their support ("alpha=(1: 1/2, 3: 1/2)").
/// Each point costs O(q n^2), independently of the number of vertices.
FrozenAnalysis AnalyseFrozenPolytope(const std::vector<Eigen::MatrixXd>& vertices,
                                     const FrozenAnalysisOptions& options = {});

}  // namespace lpv

#endif  // LPV_ANALYSIS_FROZEN_ANALYSIS_H_
