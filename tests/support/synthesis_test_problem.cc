#include "tests/support/synthesis_test_problem.h"

#include <Eigen/Core>
#include <algorithm>
#include <optional>
#include <random>
#include <vector>

#include "lpv/analysis/lyapunov_basis.h"
#include "lpv/analysis/matrix_function.h"
#include "lpv/model/parameter.h"
#include "tests/support/lmi_test_problems.h"

namespace lpv::testing {

std::unique_ptr<StateFeedbackLmi> MakeSynthesisBenchProblem(int n, int points, std::uint32_t seed,
                                                            double kappa) {
  const auto two = RandomPolytope(n, 2, -0.5, 0.3, seed);
  const int m = std::max(1, n / 4);
  std::mt19937 rng(seed + 7u);
  std::normal_distribution<double> g;
  const Eigen::MatrixXd B = Eigen::MatrixXd::NullaryExpr(n, m, [&] { return g(rng); });
  const Eigen::VectorXd offset = Eigen::VectorXd::Zero(1), scale = Eigen::VectorXd::Ones(1);
  const auto A = MakePolynomialFunction({{{0}, 0.5 * (two[0] + two[1])}, {{1}, 0.5 * (two[1] - two[0])}},
                                        offset, scale);
  const auto Bu = MakePolynomialFunction({{{0}, B}}, offset, scale);
  const ParameterSet parameters({Parameter("rho", "", -1.0, 1.0, std::nullopt, RateBound::Symmetric(1.0))});
  const LyapunovBasis basis = MakeLyapunovBasis(LyapunovClass::Parse("affine"), parameters);
  std::vector<Eigen::VectorXd> samples;
  for (int i = 0; i < points; ++i) {
    samples.push_back(Eigen::VectorXd::Constant(1, points == 1 ? 0.0 : -1.0 + 2.0 * i / (points - 1)));
  }
  LyapunovLmiOptions lmi_options;
  lmi_options.condition_bound = kappa;
  return std::make_unique<StateFeedbackLmi>(BuildStateFeedbackLmi(
      *A, *Bu, basis, samples, RateVertices(basis, parameters), lmi_options, 10.0));
}

}  // namespace lpv::testing
