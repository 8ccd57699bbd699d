// LMI problems with known answers shared by the backend tests.
#ifndef LPV_TESTS_SUPPORT_LMI_TEST_PROBLEMS_H_
#define LPV_TESTS_SUPPORT_LMI_TEST_PROBLEMS_H_

#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "lpv/lmi/lmi_problem.h"

namespace lpv::testing {

/// The solution of A'P + PA = -Q from the Kronecker form
/// (I (x) A' + A' (x) I) vec(P) = -vec(Q), solved by LU.
Eigen::MatrixXd LyapunovSolution(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Q);

/// Smallest eigenvalue of F(x) - margin I over all LMIs, from Evaluate().
double MinLmiEigenvalue(const LmiProblem& problem, const Eigen::VectorXd& x);

/// max t s.t. -(A_i'P + P A_i) - t I >= 0 (role `role`), P >= I,
/// kappa I - P >= 0, 1 - t >= 0: objective min -t. The common-Lyapunov margin
/// problem of the benchmark.
struct MarginProblem {
  LmiProblem problem;
  VariableId P;
  VariableId t;
};
std::unique_ptr<MarginProblem> MakeMarginProblem(const std::vector<Eigen::MatrixXd>& A,
                                                 double kappa, LmiRole role);

/// The rate-bounded parameter-dependent margin problem on a grid: A(rho) =
/// A0 + rho A1, rho in [-1, 1] at `points` equally spaced grid points,
/// |rho'| <= nu, P(rho) = P0 + rho P1: max t s.t. at every grid point and
/// both rate vertices -(A'P + PA + nu_v P1) - t I >= 0, and I <= P(rho) <=
/// kappa I, 1 - t >= 0 (the LPVTools-style gridded condition at the points).
struct RateBoundedProblem {
  LmiProblem problem;
  VariableId P0;
  VariableId P1;
  VariableId t;
};
std::unique_ptr<RateBoundedProblem> MakeRateBoundedProblem(const Eigen::MatrixXd& A0,
                                                           const Eigen::MatrixXd& A1,
                                                           int points, double nu, double kappa,
                                                           LmiRole role);

/// N matrices A0 + spread * D_i (D_i standard normal), A0 random with its
/// spectral abscissa shifted to -shift; deterministic in `seed`.
std::vector<Eigen::MatrixXd> RandomPolytope(int n, int N, double shift, double spread,
                                            std::uint32_t seed);

}  // namespace lpv::testing

#endif  // LPV_TESTS_SUPPORT_LMI_TEST_PROBLEMS_H_
