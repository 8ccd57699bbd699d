// Units-free form of a stability problem dx/dt = A(rho) x (issue 24 item 0).
//
// Stability does not depend on the units of time or of the states, but the
// numbers a solver sees do: a slow plant (A scaled by 1e-9) or states in
// mismatched units (a similarity diag(1e-4, 1e4)) put the answer below the
// solver's absolute tolerances. Before an LMI is built the problem is put in
// a scale-free form:
//
//   z = D^{-1} x        (D diagonal: balancing of the states),
//   tau = sigma t       (sigma: a time scale),
//   dz/dtau = A_n z,    A_n = D^{-1} A D / sigma,
//
// with rates of the parameters d rho / d tau = rho' / sigma and a decay rate
// alpha / sigma. D and sigma are powers of two, so A_n is computed exactly
// (barring underflow, which ComputeProblemScaling avoids): a Lyapunov
// function z'P_n z of the scaled problem is exactly x'P x with P = D^{-1}
// P_n D^{-1}, its derivative along dx/dt = A x is sigma times the scaled one,
// and every check made on the scaled numbers is a check of the original
// problem. A -> cA changes sigma by the power of two nearest c and nothing
// else, so verdicts do not depend on the units.
//
// D minimises the Frobenius norm of the scaled samples, sum_s ||D^{-1} A_s
// D||_F^2 (Osborne's iteration on powers of two, diagonal included so that
// weak couplings are not blown up), with entries between 2^-kMaxStateScale
// and 2^kMaxStateScale, and is kept only when it lowers the norm of the
// off-diagonal part by a factor of 16 or more (data with states in
// mismatched units); otherwise
// D = I and P, margins and bounds are in the user's coordinates. sigma is
// the power of two nearest to the largest Frobenius norm of the balanced
// samples.
#ifndef LPV_ANALYSIS_PROBLEM_SCALING_H_
#define LPV_ANALYSIS_PROBLEM_SCALING_H_

#include <Eigen/Core>
#include <vector>

#include "lpv/model/parameter.h"
#include "lpv/model/parameter_matrix.h"

namespace lpv {

/// Largest |log2| of a state-scaling entry.
constexpr int kMaxStateScale = 32;

/// sigma and D of the file comment.
struct ProblemScaling {
  /// sigma [1/s]: a power of two, > 0.
  double time_scale = 1.0;
  /// The diagonal of D: powers of two, n entries (empty: the identity).
  Eigen::VectorXd state_scale;
  /// The largest Frobenius norm of the balanced samples D^{-1} A_s D [1/s]
  /// (sigma is its nearest power of two; 0 for zero samples): the rate that
  /// makes a decay rate scale-free. Homogeneous in A: A -> cA gives c times
  /// it (the balancing depends only on the ratios of A's entries).
  double reference_rate = 0.0;

  bool IsIdentity() const;
  /// D (n x n; the identity when state_scale is empty).
  Eigen::VectorXd StateScale(Eigen::Index n) const;
  /// A_n = D^{-1} A D / sigma (exact).
  Eigen::MatrixXd ScaleState(const Eigen::MatrixXd& a) const;
  /// P_n = D P D: the scaled problem's Lyapunov matrix of x'P x (exact).
  Eigen::MatrixXd ToScaledLyapunov(const Eigen::MatrixXd& p) const;
  /// P = D^{-1} P_n D^{-1} (exact).
  Eigen::MatrixXd ToOriginalLyapunov(const Eigen::MatrixXd& p_scaled) const;
};

/// The scaling of the samples A_s (square, of one size, finite; at least
/// one). A family of zero matrices gets sigma = 1. Throws
/// std::invalid_argument for no samples or matrices of different sizes.
/// `balance` false: D = I (only sigma).
ProblemScaling ComputeProblemScaling(const std::vector<Eigen::MatrixXd>& samples, bool balance = true);

/// diag(left) M(rho) diag(right) for every term, vertex or grid value of M
/// (left: M.rows() entries, right: M.cols(); std::invalid_argument
/// otherwise). Exact for powers of two.
ParameterMatrix ScaleRowsAndColumns(const ParameterMatrix& m, const Eigen::VectorXd& left,
                                    const Eigen::VectorXd& right);

/// The parameters with every rate bound divided by sigma (ranges, grids and
/// names unchanged): the rates in scaled time.
ParameterSet ScaleRates(const ParameterSet& parameters, double sigma);

/// A rate bound divided by sigma (unbounded stays unbounded).
RateBound ScaleRate(const RateBound& rate, double sigma);

}  // namespace lpv

#endif  // LPV_ANALYSIS_PROBLEM_SCALING_H_
