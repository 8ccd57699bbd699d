// Tests of lpv/analysis/quadratic_stability: the frozen points of every model
// form (the example problem files and hand-built models), the degree check,
// the structure and values of the built LMI problem, its input checks, and
// CSDP solves of scalar problems whose optimum is known in closed form.
#include "lpv/analysis/quadratic_stability.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "lpv/core/error.h"
#include "lpv/lmi/csdp_solver.h"
#include "lpv/lmi/lmi_solver.h"
#include "lpv/model/problem_file.h"
#include "tests/support/input_error_of.h"

namespace lpv {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using ::lpv::testing_support::InputErrorOf;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

std::string ProblemPath(const std::string& name) {
  return std::string(LPV_SOURCE_DIR) + "/problems/" + name;
}

MatrixXd Mat2(double a, double b, double c, double d) {
  MatrixXd M(2, 2);
  M << a, b, c, d;
  return M;
}

VectorXd Vec(std::initializer_list<double> values) {
  VectorXd v(static_cast<Eigen::Index>(values.size()));
  Eigen::Index i = 0;
  for (double x : values) v[i++] = x;
  return v;
}

std::vector<std::string> Names(const FrozenPointSet& set) {
  std::vector<std::string> names;
  for (const FrozenPoint& p : set.points) names.push_back(p.name);
  return names;
}

// ---------------------------------------------------------------------------
// ConstantLyapunovPoints on the example files.

TEST(QuadraticStabilityPointsTest, AffineSpringGivesTheTwoEndsOfTheRange) {
  const LpvProblem problem = LoadProblemFile(ProblemPath("spring.json"));
  const FrozenPointSet set = ConstantLyapunovPoints(problem.model);
  EXPECT_EQ(set.guarantee, PointGuarantee::kWholeSet);
  EXPECT_THAT(Names(set), ElementsAre("corner (rho=0)", "corner (rho=1)"));
  // A(rho) = [[0, 1], [-2, -0.5]] + rho [[0, 0], [-1, 0]], rho in [0, 1]:
  // exact in binary.
  EXPECT_EQ(set.points[0].rho, Vec({0.0}));
  EXPECT_EQ(set.points[1].rho, Vec({1.0}));
  EXPECT_EQ(set.points[0].A, Mat2(0, 1, -2, -0.5));
  EXPECT_EQ(set.points[1].A, Mat2(0, 1, -3, -0.5));
}

TEST(QuadraticStabilityPointsTest, PolytopeGivesItsVerticesWithUnitWeights) {
  const LpvProblem problem = LoadProblemFile(ProblemPath("polytope_two_vertex.json"));
  const FrozenPointSet set = ConstantLyapunovPoints(problem.model);
  EXPECT_EQ(set.guarantee, PointGuarantee::kWholeSet);
  EXPECT_THAT(Names(set), ElementsAre("vertex 1", "vertex 2"));
  EXPECT_EQ(set.points[0].rho, Vec({1.0, 0.0}));
  EXPECT_EQ(set.points[1].rho, Vec({0.0, 1.0}));
  EXPECT_EQ(set.points[0].A, Mat2(0, 1, -1, -0.4));
  EXPECT_EQ(set.points[1].A, Mat2(0, 1, -4, -1.2));
}

TEST(QuadraticStabilityPointsTest, GriddedModelGivesGridPointsOnly) {
  const LpvProblem problem = LoadProblemFile(ProblemPath("gridded_pitch_axis.json"));
  const FrozenPointSet set = ConstantLyapunovPoints(problem.model);
  EXPECT_EQ(set.guarantee, PointGuarantee::kGridPointsOnly);
  EXPECT_STREQ(PointGuaranteeName(set.guarantee), "grid-points-only");
  // airspeed grid [40, 60, 80]; altitude has no grid: [min, max] = [0, 3000].
  // Row-major, first parameter slowest.
  EXPECT_THAT(Names(set),
              ElementsAre("grid (airspeed=40, altitude=0)", "grid (airspeed=40, altitude=3000)",
                          "grid (airspeed=60, altitude=0)", "grid (airspeed=60, altitude=3000)",
                          "grid (airspeed=80, altitude=0)", "grid (airspeed=80, altitude=3000)"));
  EXPECT_EQ(set.points[1].rho, Vec({40.0, 3000.0}));
  EXPECT_EQ(set.points[1].A, Mat2(-0.70, 1.0, -1.8, -0.9));
  EXPECT_EQ(set.points[4].rho, Vec({80.0, 0.0}));
  EXPECT_EQ(set.points[4].A, Mat2(-1.60, 1.0, -8.0, -2.0));
}

TEST(QuadraticStabilityPointsTest, QuadraticDependenceIsRejectedNamingTheMonomial) {
  // affine_two_parameter.json has the term th3*th3.
  const std::string path = ProblemPath("affine_two_parameter.json");
  const LpvProblem problem = LoadProblemFile(path);
  const std::string message = InputErrorOf([&] { ConstantLyapunovPoints(problem.model, path); });
  EXPECT_THAT(message,
              HasSubstr(path + ": A.affine: the monomial 'th3*th3' has degree 2 in 'th3'"));
  EXPECT_THAT(message, HasSubstr("--whole-set polya"));
  // Without a source the model is named.
  EXPECT_THAT(InputErrorOf([&] { ConstantLyapunovPoints(problem.model); }),
              HasSubstr("LPV model 'two-parameter polynomial model with a cross term': A.affine"));
}

// ---------------------------------------------------------------------------
// ConstantLyapunovPoints on hand-built models.

LpvModel ModelWithA(ParameterSet parameters, ParameterMatrix a) {
  LpvModelData data;
  data.name = "hand-built";
  data.parameters = std::move(parameters);
  data.a = std::move(a);
  return LpvModel(std::move(data));
}

TEST(QuadraticStabilityPointsTest, ConstantAGivesOnePointAtTheNominalValues) {
  const MatrixXd A = Mat2(0, 1, -2, -3);
  const FrozenPointSet lti = ConstantLyapunovPoints(ModelWithA({}, ParameterMatrix::Constant(A)));
  EXPECT_EQ(lti.guarantee, PointGuarantee::kWholeSet);
  ASSERT_EQ(lti.points.size(), 1u);
  EXPECT_EQ(lti.points[0].name, "constant");
  EXPECT_EQ(lti.points[0].rho.size(), 0);
  EXPECT_EQ(lti.points[0].A, A);

  const FrozenPointSet with_parameters = ConstantLyapunovPoints(
      ModelWithA(ParameterSet({Parameter("q", "", -1.0, 3.0)}), ParameterMatrix::Constant(A)));
  ASSERT_EQ(with_parameters.points.size(), 1u);
  EXPECT_EQ(with_parameters.points[0].rho, Vec({1.0}));
  EXPECT_EQ(with_parameters.points[0].A, A);

  // A polynomial with only the constant term depends on no parameter either.
  const FrozenPointSet constant_polynomial =
      ConstantLyapunovPoints(ModelWithA(ParameterSet({Parameter("q", "", -1.0, 3.0, 0.0)}),
                                        ParameterMatrix::Polynomial(1, {{{0}, A}})));
  ASSERT_EQ(constant_polynomial.points.size(), 1u);
  EXPECT_EQ(constant_polynomial.points[0].name, "constant");
  EXPECT_EQ(constant_polynomial.points[0].rho, Vec({0.0}));
}

// rho in [-1, 1], p in [0, 10] (unused by A), q in [0.5, 2];
// A = A0 + rho A1 + q A2 + rho*q A3 + q*q * 0 (an all-zero quadratic term).
LpvModel MultiAffineModel() {
  const ParameterSet parameters({Parameter("rho", "1", -1.0, 1.0), Parameter("p", "", 0.0, 10.0),
                                 Parameter("q", "rad/s", 0.5, 2.0)});
  const ParameterMatrix a = ParameterMatrix::Polynomial(3, {{{0, 0, 0}, Mat2(-1, 1, 0, -2)},
                                                            {{1, 0, 0}, Mat2(0.3, 0, 0.5, 0)},
                                                            {{0, 0, 1}, Mat2(0, -0.4, 0, 0.2)},
                                                            {{1, 0, 1}, Mat2(0.1, 0, 0, -0.3)},
                                                            {{0, 0, 2}, MatrixXd::Zero(2, 2)}});
  return ModelWithA(parameters, a);
}

TEST(QuadraticStabilityPointsTest, MultiAffineAGivesTheCornersOfTheParametersItDependsOn) {
  const LpvModel model = MultiAffineModel();
  const FrozenPointSet set = ConstantLyapunovPoints(model);
  EXPECT_EQ(set.guarantee, PointGuarantee::kWholeSet);
  EXPECT_STREQ(PointGuaranteeName(set.guarantee), "whole-set");
  // p does not appear in A (and q*q has a zero coefficient): 4 corners over
  // (rho, q), rho slowest, p at its nominal value 5.
  EXPECT_THAT(Names(set), ElementsAre("corner (rho=-1, q=0.5)", "corner (rho=-1, q=2)",
                                      "corner (rho=1, q=0.5)", "corner (rho=1, q=2)"));
  EXPECT_EQ(set.points[0].rho, Vec({-1.0, 5.0, 0.5}));
  EXPECT_EQ(set.points[3].rho, Vec({1.0, 5.0, 2.0}));
  for (const FrozenPoint& point : set.points) {
    EXPECT_EQ(point.A, model.a().Evaluate(point.rho)) << point.name;
  }
}

// The claim behind kWholeSet: for any symmetric P, the largest eigenvalue of
// A(rho)'P + PA(rho) over the box is at most its largest value at the corners.
// Checked on a 21 x 21 x 21 grid of the box for random P (the bound is exact
// in real arithmetic; 1e-12 covers rounding of the eigenvalues, whose
// magnitudes are below 100 here).
TEST(QuadraticStabilityPointsTest, CornersBoundTheLyapunovDerivativeOverTheBox) {
  const LpvModel model = MultiAffineModel();
  const FrozenPointSet set = ConstantLyapunovPoints(model);
  std::mt19937 random(7);
  std::normal_distribution<double> normal;
  auto lambda_max = [](const MatrixXd& P, const MatrixXd& A) {
    Eigen::SelfAdjointEigenSolver<MatrixXd> eig(A.transpose() * P + P * A, Eigen::EigenvaluesOnly);
    return eig.eigenvalues().maxCoeff();
  };
  for (int trial = 0; trial < 5; ++trial) {
    MatrixXd G(2, 2);
    for (int k = 0; k < 4; ++k) G.data()[k] = normal(random);
    const MatrixXd P = G * G.transpose() + 0.1 * MatrixXd::Identity(2, 2);
    double corner_max = -std::numeric_limits<double>::infinity();
    for (const FrozenPoint& point : set.points)
      corner_max = std::max(corner_max, lambda_max(P, point.A));
    double box_max = -std::numeric_limits<double>::infinity();
    for (int i = 0; i <= 20; ++i) {
      for (int j = 0; j <= 20; ++j) {
        for (int k = 0; k <= 20; ++k) {
          const VectorXd rho = Vec({-1.0 + 0.1 * i, 0.5 * j, 0.5 + 0.075 * k});
          box_max = std::max(box_max, lambda_max(P, model.a().Evaluate(rho)));
        }
      }
    }
    EXPECT_LE(box_max, corner_max + 1e-12) << "trial " << trial;
  }
}

TEST(QuadraticStabilityPointsTest, DegreeCheckLooksAtEachParameterSeparately) {
  const ParameterSet parameters({Parameter("a", "", 0.0, 1.0), Parameter("b", "", 0.0, 1.0)});
  const MatrixXd I = MatrixXd::Identity(2, 2);
  // a*b is multi-affine (total degree 2): accepted.
  EXPECT_EQ(ConstantLyapunovPoints(
                ModelWithA(parameters, ParameterMatrix::Polynomial(2, {{{0, 0}, -I}, {{1, 1}, I}})))
                .points.size(),
            4u);
  // a*a*b: degree 2 in a.
  EXPECT_THAT(InputErrorOf([&] {
                ConstantLyapunovPoints(ModelWithA(parameters, ParameterMatrix::Polynomial(
                                                                  2, {{{0, 0}, -I}, {{2, 1}, I}})),
                                       "m.json");
              }),
              HasSubstr("m.json: A.affine: the monomial 'a*a*b' has degree 2 in 'a'"));
}

TEST(QuadraticStabilityPointsTest, TooManyCornerParametersAreRejected) {
  std::vector<Parameter> list;
  std::vector<PolynomialTerm> terms = {{std::vector<int>(21, 0), -MatrixXd::Identity(1, 1)}};
  for (int j = 0; j < 21; ++j) {
    list.emplace_back("r" + std::to_string(j), "", 0.0, 1.0);
    std::vector<int> exponents(21, 0);
    exponents[static_cast<std::size_t>(j)] = 1;
    terms.push_back({exponents, MatrixXd::Constant(1, 1, 0.01)});
  }
  const LpvModel model = ModelWithA(ParameterSet(list), ParameterMatrix::Polynomial(21, terms));
  EXPECT_THAT(InputErrorOf([&] { ConstantLyapunovPoints(model); }),
              HasSubstr("A depends on more than 20 parameters"));
}

// ---------------------------------------------------------------------------
// BuildQuadraticStabilityLmi: structure and values.

// A = [[0, 1], [-2, -3]] (eigenvalues -1, -2) and its Lyapunov solution
// A'P + PA = -I: P = [[1.25, 0.25], [0.25, 0.25]] (exact in binary).
const MatrixXd kHurwitz = Mat2(0, 1, -2, -3);
const MatrixXd kLyapunov = Mat2(1.25, 0.25, 0.25, 0.25);

TEST(QuadraticStabilityLmiTest, ProblemHasTheDocumentedStructure) {
  QuadraticStabilityOptions options;
  options.condition_bound = 50.0;
  const QuadraticStabilityLmi lmi = BuildQuadraticStabilityLmi(
      {kHurwitz, Mat2(-1, 0, 0, -1), Mat2(0, 1, -1, -1)}, {"one", "two", "three"}, options);
  const LmiProblem& problem = lmi.problem;
  ASSERT_EQ(problem.variables().size(), 2u);
  EXPECT_EQ(lmi.P.index, 0);
  EXPECT_EQ(lmi.t.index, 1);
  EXPECT_EQ(problem.variable(lmi.P).name, "P");
  EXPECT_EQ(problem.variable(lmi.P).structure, VariableStructure::kSymmetric);
  EXPECT_EQ(problem.variable(lmi.P).rows, 2);
  EXPECT_EQ(problem.variable(lmi.t).name, "t");
  EXPECT_EQ(problem.variable(lmi.t).offset, 3);
  EXPECT_EQ(problem.num_scalars(), 4);  // n(n+1)/2 + 1
  EXPECT_TRUE(problem.equalities().empty());
  std::vector<std::string> names;
  for (const LmiConstraint& c : problem.lmis()) {
    names.push_back(c.name);
    EXPECT_EQ(c.margin, 0.0) << c.name;
  }
  EXPECT_THAT(names, ElementsAre("P >= I", "P <= kappa I", "lyapunov at one", "lyapunov at two",
                                 "lyapunov at three", "t <= 1"));
  EXPECT_THAT(lmi.point_names, ElementsAre("one", "two", "three"));
  EXPECT_EQ(problem.objective(), Vec({0, 0, 0, -1}));
  EXPECT_EQ(problem.objective_constant(), 0.0);
}

// x = (P00, P01, P11, t).
VectorXd PointX(const MatrixXd& P, double t) { return Vec({P(0, 0), P(0, 1), P(1, 1), t}); }

TEST(QuadraticStabilityLmiTest, EvaluateAtTheLyapunovSolutionGivesTheExpectedMatrices) {
  QuadraticStabilityOptions options;
  options.condition_bound = 4.0;
  const QuadraticStabilityLmi lmi = BuildQuadraticStabilityLmi({kHurwitz}, {"nominal"}, options);
  ASSERT_EQ(kHurwitz.transpose() * kLyapunov + kLyapunov * kHurwitz, -MatrixXd::Identity(2, 2));
  const VectorXd x = PointX(kLyapunov, 0.5);
  const auto& lmis = lmi.problem.lmis();
  ASSERT_EQ(lmis.size(), 4u);
  const MatrixXd I = MatrixXd::Identity(2, 2);
  // All entries are exact in binary: equality is expected.
  EXPECT_EQ(lmi.problem.Evaluate(lmis[0].F, x), kLyapunov - I);
  EXPECT_EQ(lmi.problem.Evaluate(lmis[1].F, x), 4.0 * I - kLyapunov);
  EXPECT_EQ(lmi.problem.Evaluate(lmis[2].F, x), 0.5 * I);  // -(A'P + PA) - t I = I - 0.5 I
  EXPECT_EQ(lmi.problem.Evaluate(lmis[3].F, x), MatrixXd::Constant(1, 1, 0.5));
  EXPECT_EQ(lmi.problem.objective().dot(x), -0.5);
}

TEST(QuadraticStabilityLmiTest, DecayRateShiftsTheLyapunovInequality) {
  QuadraticStabilityOptions options;
  options.decay_rate = 0.25;
  const QuadraticStabilityLmi lmi = BuildQuadraticStabilityLmi({kHurwitz}, {"nominal"}, options);
  const VectorXd x = PointX(kLyapunov, 0.125);
  // -(A'P + PA + 2 alpha P) - t I = I - 0.5 P - 0.125 I.
  const MatrixXd expected = 0.875 * MatrixXd::Identity(2, 2) - 0.5 * kLyapunov;
  EXPECT_TRUE(lmi.problem.Evaluate(lmi.problem.lmis()[2].F, x).isApprox(expected, 1e-15));
}

TEST(QuadraticStabilityLmiTest, PointSetOverloadUsesTheNamesAndMatrices) {
  const LpvProblem problem = LoadProblemFile(ProblemPath("polytope_two_vertex.json"));
  const FrozenPointSet set = ConstantLyapunovPoints(problem.model);
  const QuadraticStabilityLmi lmi = BuildQuadraticStabilityLmi(set);
  EXPECT_THAT(lmi.point_names, ElementsAre("vertex 1", "vertex 2"));
  ASSERT_EQ(lmi.problem.lmis().size(), 5u);
  EXPECT_EQ(lmi.problem.lmis()[3].name, "lyapunov at vertex 2");
  // At P = I, t = 0: -(A'+A) for vertex 2 = -[[0, -3], [-3, -2.4]].
  const VectorXd x = PointX(MatrixXd::Identity(2, 2), 0.0);
  EXPECT_TRUE(lmi.problem.Evaluate(lmi.problem.lmis()[3].F, x).isApprox(Mat2(0, 3, 3, 2.4), 1e-15));
  // Default condition bound 1e4.
  EXPECT_EQ(lmi.problem.Evaluate(lmi.problem.lmis()[1].F, x), 9999.0 * MatrixXd::Identity(2, 2));
}

TEST(QuadraticStabilityLmiTest, BadInputsAreRejected) {
  const MatrixXd A = kHurwitz;
  auto error_of = [](const std::vector<MatrixXd>& list, const std::vector<std::string>& names,
                     const QuadraticStabilityOptions& options = {}) {
    return InputErrorOf([&] { BuildQuadraticStabilityLmi(list, names, options); });
  };
  EXPECT_THAT(error_of({}, {}), HasSubstr("quadratic stability LMI: A: no points"));
  EXPECT_THAT(error_of({MatrixXd::Zero(2, 3)}, {"x"}), HasSubstr("A[0] (x): must be square"));
  EXPECT_THAT(error_of({MatrixXd()}, {"x"}), HasSubstr("A[0] (x): must be square and non-empty"));
  EXPECT_THAT(error_of({A, MatrixXd::Identity(3, 3)}, {"x", "y"}),
              HasSubstr("A[1] (y): must have the size of A[0], 2x2 (got 3x3)"));
  MatrixXd nan = A;
  nan(1, 0) = std::nan("");
  EXPECT_THAT(error_of({A, nan}, {"x", "y"}), HasSubstr("A[1] (y): has a NaN or infinite entry"));
  MatrixXd inf = A;
  inf(0, 0) = std::numeric_limits<double>::infinity();
  EXPECT_THAT(error_of({inf}, {"x"}), HasSubstr("NaN or infinite"));
  EXPECT_THAT(error_of({A, A}, {"x"}), HasSubstr("names: one name per matrix is needed (2 "
                                                 "matrices) (got 1 names)"));
  EXPECT_THAT(error_of({A, A}, {"x", "x"}), HasSubstr("names[1]: duplicate point name (got 'x')"));

  QuadraticStabilityOptions options;
  options.decay_rate = -0.1;
  EXPECT_THAT(error_of({A}, {"x"}, options),
              HasSubstr("options: decay_rate: must be finite and >= 0 (1/s) (got -0.1)"));
  options.decay_rate = std::nan("");
  EXPECT_THAT(error_of({A}, {"x"}, options), HasSubstr("decay_rate"));
  options.decay_rate = 0.0;
  for (double kappa : {1.0, 0.5, -2.0, std::nan(""), std::numeric_limits<double>::infinity()}) {
    options.condition_bound = kappa;
    EXPECT_THAT(error_of({A}, {"x"}, options), HasSubstr("condition_bound: must be finite and > 1"))
        << kappa;
    std::string message;
    EXPECT_FALSE(options.IsValid(&message));
    EXPECT_THAT(message, HasSubstr("condition_bound"));
    EXPECT_FALSE(options.IsValid(nullptr));
  }
  EXPECT_TRUE(QuadraticStabilityOptions().IsValid(nullptr));
}

// ---------------------------------------------------------------------------
// Solves with the CSDP backend.
//
// Tolerance 1e-6: CSDP stops at a relative gap and infeasibility of 1e-8
// (LmiSolveOptions::tolerance); 1e-6 leaves two orders of magnitude for the
// conditioning of these small problems.

LmiSolution Solve(const QuadraticStabilityLmi& lmi) {
  const LmiSolution solution = MakeCsdpSolver()->Solve(lmi.problem, {});
  EXPECT_EQ(solution.status, SolverStatus::kSolved) << solution.raw_status;
  return solution;
}

// A = [-a] (1 x 1), alpha = 0: p >= 1, p <= kappa, 2 a p - t >= 0, t <= 1,
// maximise t. For a > 0 the best p is kappa: t* = min(1, 2 a kappa); for
// a < 0 it is p = 1: t* = 2 a.
struct ScalarCase {
  double a;
  double kappa;
  double t_star;
  double p_min;  // the optimal p lies in [p_min, p_max]
  double p_max;
};

TEST(QuadraticStabilityCsdpTest, ScalarOptimaMatchTheHandComputation) {
  const ScalarCase cases[] = {
      {0.5, 4.0, 1.0, 1.0, 4.0},    // 2 a kappa = 4: saturated at 1, any p >= 1 / (2a) = 1
      {0.01, 4.0, 0.08, 4.0, 4.0},  // 2 a kappa = 0.08 < 1: p = kappa
      {-0.5, 4.0, -1.0, 1.0, 1.0},  // unstable: t* = 2 a * 1 = -1 at p = 1
  };
  for (const ScalarCase& c : cases) {
    QuadraticStabilityOptions options;
    options.condition_bound = c.kappa;
    const QuadraticStabilityLmi lmi =
        BuildQuadraticStabilityLmi({MatrixXd::Constant(1, 1, -c.a)}, {"scalar"}, options);
    const LmiSolution solution = Solve(lmi);
    ASSERT_EQ(solution.x.size(), 2);
    const double p = lmi.problem.VariableValue(lmi.P, solution.x)(0, 0);
    const double t = lmi.problem.VariableValue(lmi.t, solution.x)(0, 0);
    EXPECT_NEAR(t, c.t_star, 1e-6) << "a = " << c.a;
    EXPECT_NEAR(solution.primal_objective, -c.t_star, 1e-6) << "a = " << c.a;
    EXPECT_GE(p, c.p_min - 1e-6) << "a = " << c.a;
    EXPECT_LE(p, c.p_max + 1e-6) << "a = " << c.a;
  }
}

// A Hurwitz matrix is comfortably feasible: the Lyapunov solution
// [[1.25, 0.25], [0.25, 0.25]] has eigenvalues 0.75 -+ sqrt(0.3125) (0.191,
// 1.309; condition number 6.85), and scaled to lambda_min = 1 it gives
// -(A'P + PA) = I / 0.191 >= 5.2 I. So with kappa = 10, t* = 1, and the
// returned P passes an independent eigenvalue check.
TEST(QuadraticStabilityCsdpTest, HurwitzMatrixSaturatesAtOne) {
  QuadraticStabilityOptions options;
  options.condition_bound = 10.0;
  const QuadraticStabilityLmi lmi = BuildQuadraticStabilityLmi({kHurwitz}, {"nominal"}, options);
  const LmiSolution solution = Solve(lmi);
  const MatrixXd P = lmi.problem.VariableValue(lmi.P, solution.x);
  const double t = lmi.problem.VariableValue(lmi.t, solution.x)(0, 0);
  EXPECT_NEAR(t, 1.0, 1e-6);
  Eigen::SelfAdjointEigenSolver<MatrixXd> p_eig(P, Eigen::EigenvaluesOnly);
  Eigen::SelfAdjointEigenSolver<MatrixXd> l_eig(-(kHurwitz.transpose() * P + P * kHurwitz),
                                                Eigen::EigenvaluesOnly);
  EXPECT_GE(p_eig.eigenvalues().minCoeff(), 1.0 - 1e-6);
  EXPECT_LE(p_eig.eigenvalues().maxCoeff(), 10.0 + 1e-6);
  EXPECT_GE(l_eig.eigenvalues().minCoeff(), 1.0 - 1e-6);
}

// With the default kappa = 1e4 the constant kappa I dominates the data:
// CSDP's relative infeasibility 1e-8 is relative to 1 + |C|_F, where C holds
// the constants of all blocks (|C|_F = sqrt(n kappa^2 + n + 1) = 1.41e4 for
// n = 2), so t is only accurate to about 1e-8 (1 + |C|_F) = 1.4e-4 absolute
// (measured: t = 1 + 2.9e-5). Checked at that accuracy, not 1e-6.
TEST(QuadraticStabilityCsdpTest, DefaultConditionBoundLimitsTheAccuracyOfT) {
  const QuadraticStabilityLmi lmi = BuildQuadraticStabilityLmi({kHurwitz}, {"nominal"});
  const LmiSolution solution = Solve(lmi);
  const double t = lmi.problem.VariableValue(lmi.t, solution.x)(0, 0);
  const double c_norm = std::sqrt(2.0 * 1e4 * 1e4 + 2.0 + 1.0);
  EXPECT_NEAR(t, 1.0, 1e-8 * (1.0 + c_norm));
}

}  // namespace
}  // namespace lpv
