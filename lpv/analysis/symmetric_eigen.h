// Smallest eigenvalue of a symmetric matrix with the rounding allowance of
// its computation, the rule of lpv/lmi/verdict.h (10 n eps max(1, ||M||_2)):
// a matrix counts as positive definite only when its smallest eigenvalue
// exceeds the allowance. Used by the whole-set and vertex checks.
#ifndef LPV_ANALYSIS_SYMMETRIC_EIGEN_H_
#define LPV_ANALYSIS_SYMMETRIC_EIGEN_H_

#include <Eigen/Core>

#include "lpv/lmi/definiteness.h"

namespace lpv {

struct SmallestEigenvalue {
  double value = 0.0;      ///< lambda_min of (M + M') / 2
  double allowance = 0.0;  ///< 10 n eps max(1, ||M||_2)
  double largest = 0.0;    ///< lambda_max of (M + M') / 2
};

/// For a square, finite M (n >= 1).
SmallestEigenvalue SmallestSymmetricEigenvalue(const Eigen::MatrixXd& m);



}  // namespace lpv

#endif  // LPV_ANALYSIS_SYMMETRIC_EIGEN_H_
