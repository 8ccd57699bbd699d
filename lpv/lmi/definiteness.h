// Rigorous positive-definiteness tests of computed symmetric matrices, with
// the rounding of the matrix itself and of the eigensolver bounded, in a
// form that does not depend on the units of the rows (Jacobi scaling by
// powers of two). Shared by the verdicts on LMI solutions (verdict.h) and the
// whole-set checks of lpv/analysis.
#ifndef LPV_LMI_DEFINITENESS_H_
#define LPV_LMI_DEFINITENESS_H_

#include <Eigen/Core>

namespace lpv {

/// A rigorous test that the exact symmetric matrix S_exact is positive
/// definite, given the computed S (symmetrised here) and a bound E >= 0 on
/// its error, |S - S_exact| <= E entrywise (empty E: S is exact).
struct DefinitenessBound {
  /// S_exact is positive definite (one of the two bounds below is > 0).
  bool positive = false;
  /// A lower bound on lambda_min(S_exact) (may be negative): the larger of
  ///  - the plain bound lambda_min(S) - 10 n eps ||S||_2 - ||E||_F, and
  ///  - the Jacobi-scaled bound (lambda_min(H) - 10 n eps ||H||_2 -
  ///    ||Delta E Delta||_F) min_i Delta_i^-2, H = Delta S Delta with Delta_i
  ///    the power of two nearest S_ii^-1/2 (exact), which does not depend on
  ///    the units of the rows: a matrix with a slow and a fast mode passes
  ///    when its scaled form is well inside the cone.
  double lower = 0.0;
  double smallest = 0.0;  ///< lambda_min(S) as computed
  double largest = 0.0;   ///< lambda_max(S) as computed
};
DefinitenessBound PositiveDefiniteBound(const Eigen::MatrixXd& s, const Eigen::MatrixXd& error = Eigen::MatrixXd());

/// gamma_k = k eps / (1 - k eps) (Higham, "Accuracy and Stability of
/// Numerical Algorithms", 2nd ed., Lemma 3.1): a sum of k products formed in
/// floating point is within gamma_k of the same sum of magnitudes.
double RoundingGamma(int k);

/// The power of two nearest to d^-1/2 for d > 0 (within a factor 2), the
/// Jacobi scale of a diagonal entry d.
double InverseSqrtPowerOfTwo(double d);

}  // namespace lpv

#endif  // LPV_LMI_DEFINITENESS_H_
