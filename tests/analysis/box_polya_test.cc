// Tests of lpv/analysis/box_polya.h: the Bernstein (Polya) coefficient
// conditions over a parameter box.
//
//  - The coefficients of known polynomials, computed by hand.
//  - A scalar closed form where the Polya order decides: a(rho) = -0.3 +
//    rho - rho^2 on [0, 1] is negative everywhere (its maximum is -0.05 at
//    rho = 1/2), but its Bernstein coefficients of degree D are
//    b_m = -0.3 + m/D - m(m - 1)/(D(D - 1)), whose largest is 0 at D = 6
//    (order 4) and -1/70 at D = 7 (order 5). With a constant P = p in
//    [1/kappa, 1] the margin form's optimum is t* = -2 max_m b_m = 1/35 at
//    order 5, and order 4 gives no certificate.
//  - The certified margin is a lower bound of the true one at dense points
//    of the box (recomputed here from A, P and the rate vertices, not from
//    the coefficients), on both LMI backends.
//  - A class without a Lyapunov function is proven infeasible at samples.
//  - Models and classes the conditions do not take are refused.
#include "lpv/analysis/box_polya.h"
#include "lpv/analysis/certify.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>

#include "lpv/analysis/symmetric_eigen.h"
#include "lpv/core/error.h"
#include "lpv/lmi/csdp_solver.h"
#include "lpv/lmi/ipopt_solver.h"
#include "lpv/model/problem_file.h"

namespace lpv {
namespace {

std::vector<std::shared_ptr<LmiSolver>> Backends() {
  return {std::shared_ptr<LmiSolver>(MakeIpoptSolver()), std::shared_ptr<LmiSolver>(MakeCsdpSolver())};
}

Eigen::MatrixXd Scalar(double x) { return Eigen::MatrixXd::Constant(1, 1, x); }

CertifyOptions BoxOptions(const char* lyapunov, int polya = 0) {
  CertifyOptions o;
  o.lyapunov = LyapunovClass::Parse(lyapunov);
  o.polya_order = polya;
  o.box_conditions = CertifyOptions::BoxConditions::kPolya;
  return o;
}

LpvProblem Problem(const char* file) {
  return LoadProblemFile(std::string(LPV_SOURCE_DIR) + "/problems/" + file);
}

TEST(BoxPolyaTest, BernsteinCoefficientsOfKnownPolynomials) {
  // rho in [1, 3]: rho = 1 + 2u, rho^2 = 1 + 4u + 4u^2, whose Bernstein
  // coefficients are (1, 3, 9) at degree 2 and (1, 7/3, 5, 9) at degree 3.
  const ParameterSet set({Parameter("rho", "", 1.0, 3.0, std::nullopt, RateBound::Symmetric(1.0))});
  const std::vector<PolynomialTerm> square = {{{2}, Scalar(1.0)}};
  const LyapunovBasis constant = MakeLyapunovBasis(LyapunovClass::Parse("constant"), set);
  BoxPolyaData d = BuildBoxPolyaData(square, set, constant, 0, 0.0, RateVertices(constant, set));
  ASSERT_EQ(d.m_degrees, std::vector<int>({2}));
  ASSERT_EQ(d.derivative_a.size(), 3u);
  const double degree2[] = {1.0, 3.0, 9.0};
  for (int m = 0; m < 3; ++m) EXPECT_NEAR(d.derivative_a[m][0](0, 0), degree2[m], 1e-14) << m;
  d = BuildBoxPolyaData(square, set, constant, 1, 0.0, RateVertices(constant, set));
  ASSERT_EQ(d.derivative_a.size(), 4u);
  const double degree3[] = {1.0, 7.0 / 3.0, 5.0, 9.0};
  for (int m = 0; m < 4; ++m) EXPECT_NEAR(d.derivative_a[m][0](0, 0), degree3[m], 1e-14) << m;
  // A constant P: positivity coefficients 1, no rate term.
  for (const auto& row : d.positivity) EXPECT_EQ(row, std::vector<double>({1.0}));
  for (const auto& row : d.derivative_s.front()) EXPECT_EQ(row[0], 0.0);

  // An affine P = P0 + theta P1 with theta = rho - 2 = 2u - 1: theta's
  // coefficients at degree 1 are (-1, 1); its derivative d theta/d rho = 1,
  // so at the rate vertex +1 the rate weight of P1 is 1 in every
  // coefficient, with the decay 0.5 adding 2 * 0.5 * phi_k.
  const LyapunovBasis affine = MakeLyapunovBasis(LyapunovClass::Parse("affine"), set);
  const std::vector<Eigen::VectorXd> rates = RateVertices(affine, set);
  ASSERT_EQ(rates.size(), 2u);
  d = BuildBoxPolyaData({{{1}, Scalar(-1.0)}}, set, affine, 0, 0.5, rates);
  ASSERT_EQ(d.p_degrees, std::vector<int>({1}));
  ASSERT_EQ(d.positivity.size(), 2u);
  EXPECT_EQ(d.positivity[0], std::vector<double>({1.0, -1.0}));
  EXPECT_EQ(d.positivity[1], std::vector<double>({1.0, 1.0}));
  // A(rho) = -rho = -1 - 2u; C_1 = theta A = (2u - 1)(-1 - 2u) = 1 - 4u^2:
  // degree 2, coefficients (1, 1, -3); C_0 = A: (-1, -2, -3).
  ASSERT_EQ(d.m_degrees, std::vector<int>({2}));
  const double c0[] = {-1.0, -2.0, -3.0}, c1[] = {1.0, 1.0, -3.0};
  for (int m = 0; m < 3; ++m) {
    EXPECT_NEAR(d.derivative_a[m][0](0, 0), c0[m], 1e-14);
    EXPECT_NEAR(d.derivative_a[m][1](0, 0), c1[m], 1e-14);
  }
  const int up = rates[0](0) > 0 ? 0 : 1;
  // s_0 = 2 * 0.5 * 1 = 1; s_1 = theta + v: at m = 0, 1, 2 theta's degree-2
  // coefficients are (-1, 0, 1).
  const double theta2[] = {-1.0, 0.0, 1.0};
  for (int m = 0; m < 3; ++m) {
    EXPECT_NEAR(d.derivative_s[up][m][0], 1.0, 1e-14);
    EXPECT_NEAR(d.derivative_s[up][m][1], theta2[m] + 1.0, 1e-14);
    EXPECT_NEAR(d.derivative_s[1 - up][m][1], theta2[m] - 1.0, 1e-14);
  }
}

TEST(BoxPolyaTest, RateWeightsCarryTheBasisScaleAndExponents) {
  // rho in [0, 4]: theta = (rho - 2) / 2 = 2u - 1 (scale 2), poly:2 basis
  // 1, theta, theta^2, A = -rho = -4u. dphi/drho = 0, 1/2, theta (= 2 theta
  // / 2): the scale and the exponent both show. The derivative condition
  // has degree 1 + 2 = 3, where theta's coefficients are -1 + 2m/3.
  const ParameterSet set({Parameter("rho", "", 0.0, 4.0, std::nullopt, RateBound::Symmetric(1.0))});
  const LyapunovBasis basis = MakeLyapunovBasis(LyapunovClass::Parse("poly:2"), set);
  ASSERT_EQ(basis.exponents, std::vector<std::vector<int>>({{0}, {1}, {2}}));
  const std::vector<Eigen::VectorXd> rates = RateVertices(basis, set);
  const BoxPolyaData d = BuildBoxPolyaData({{{1}, Scalar(-1.0)}}, set, basis, 0, 0.0, rates);
  ASSERT_EQ(d.m_degrees, std::vector<int>({3}));
  for (std::size_t r = 0; r < rates.size(); ++r) {
    const double v = rates[r](0);
    for (int m = 0; m <= 3; ++m) {
      const double theta = -1.0 + 2.0 * m / 3.0;
      EXPECT_NEAR(d.derivative_s[r][m][0], 0.0, 1e-14);
      EXPECT_NEAR(d.derivative_s[r][m][1], 0.5 * v, 1e-14) << "rate " << v;
      EXPECT_NEAR(d.derivative_s[r][m][2], theta * v, 1e-14) << "rate " << v << ", m " << m;
    }
  }
  // theta^2 = 1 - 4u + 4u^2 at degree 2: (1, -1, 1).
  ASSERT_EQ(d.positivity.size(), 3u);
  EXPECT_NEAR(d.positivity[1][2], -1.0, 1e-14);
  // The coefficients' bounds hold their absolute values.
  for (std::size_t m = 0; m < d.derivative_a.size(); ++m) {
    for (std::size_t k = 0; k < 3; ++k) EXPECT_GE(d.derivative_a_bound[m][k], d.derivative_a[m][k].norm());
  }
  EXPECT_GT(d.rounding, 0.0);
  EXPECT_LT(d.rounding, 1e-13);
}

TEST(BoxPolyaTest, CornerCoefficientsAreTheValuesAtTheCorners) {
  // A Bernstein expansion interpolates at the box's corners: the coefficient
  // at m in {0, D}^d is the function's value there. Checked against A, the
  // basis values and its rate derivatives evaluated directly (not through
  // the expansion), for affine_two_parameter.json (degree 2 in th3, a cross
  // term) with poly:2.
  const LpvProblem problem = Problem("affine_two_parameter.json");
  const ParameterSet& set = problem.model.parameters();
  const LyapunovBasis basis = MakeLyapunovBasis(LyapunovClass::Parse("poly:2"), set);
  const std::vector<Eigen::VectorXd> rates = RateVertices(basis, set);
  const double decay = 0.3;
  const BoxPolyaData d = BuildBoxPolyaData(problem.model.a().terms(), set, basis, 1, decay, rates);
  ASSERT_EQ(d.m_degrees.size(), 2u);
  const MatrixFunctionPtr A = MakeFunction(problem.model.a(), 2);
  const int D0 = d.m_degrees[0], D1 = d.m_degrees[1];
  for (const int c0 : {0, 1}) {
    for (const int c1 : {0, 1}) {
      const std::size_t m = static_cast<std::size_t>(c0 * D0 * (D1 + 1) + c1 * D1);  // first axis slowest
      Eigen::VectorXd rho(2);
      rho << (c0 ? set[0].max() : set[0].min()), (c1 ? set[1].max() : set[1].min());
      const Eigen::VectorXd phi = basis.Values(rho);
      for (std::size_t k = 0; k < basis.size(); ++k) {
        const auto kk = static_cast<Eigen::Index>(k);
        EXPECT_NEAR((d.derivative_a[m][k] - phi(kk) * A->Evaluate(rho)).norm(), 0.0, 1e-12) << m << " " << k;
        for (std::size_t r = 0; r < rates.size(); ++r) {
          const double expected = 2.0 * decay * phi(kk) + basis.RateDerivatives(rho, rates[r])(kk);
          EXPECT_NEAR(d.derivative_s[r][m][k], expected, 1e-12) << m << " " << k << " " << r;
        }
      }
    }
  }
}

TEST(BoxPolyaTest, PolyaOrderDecidesOnAScalarClosedForm) {
  const LpvProblem problem = ParseProblem(R"({
    "format": "lpv-problem/1", "name": "scalar quadratic",
    "parameters": [{"name": "rho", "unit": "1", "min": 0, "max": 1, "rate": "unbounded"}],
    "A": {"affine": {"1": [[-0.3]], "rho": [[1]], "rho*rho": [[-1]]}}
  })", "scalar quadratic");
  for (const auto& solver : Backends()) {
    const CertifyReport order4 = CertifyModel(problem.model, *solver, BoxOptions("constant", 4));
    EXPECT_NE(order4.verdict, Verdict::kFeasible) << solver->name() << ": " << order4.summary;
    // Every frozen system is stable and a constant P exists (n = 1): never
    // reported infeasible.
    EXPECT_EQ(order4.verdict, Verdict::kUnknown) << order4.summary;
    const CertifyReport order5 = CertifyModel(problem.model, *solver, BoxOptions("constant", 5));
    ASSERT_EQ(order5.verdict, Verdict::kFeasible) << solver->name() << ": " << order5.summary;
    EXPECT_EQ(order5.guarantee, CertificateGuarantee::kWholeSetBoxPolya);
    // t* = 1/35 to the solvers' tolerance (1e-8 relative gap; 1e-6 leaves
    // room for CSDP's last digits).
    EXPECT_NEAR(order5.lmi_margin, 1.0 / 35.0, 1e-6) << solver->name();
    // The certified margin (the check at P, less rounding allowances) is
    // at most t* and at most the true least value of -2 a p = 0.1 p.
    EXPECT_GT(order5.margin, 0.0);
    EXPECT_LE(order5.margin, 1.0 / 35.0 + 1e-6);
    EXPECT_LE(order5.margin, 0.1 * order5.P[0](0, 0) + 1e-12);
    EXPECT_EQ(order5.bernstein_coefficients, 6u + 8u);  // P at degree 5, the derivative at 7
  }
}

// lambda_min(-(A'P + PA + 2 a P + dP/dt)) at `points` x `rates` and P's
// eigenvalue range, recomputed from the model, the basis and the P_k.
struct Dense {
  double margin = 1e300, p_min = 1e300, p_max = -1e300;
};
Dense DenseCheck(const LpvModel& model, const CertifyReport& r, int per_axis, double decay) {
  const std::size_t d = model.parameters().size();
  const MatrixFunctionPtr A = MakeFunction(model.a(), d);
  Dense out;
  std::vector<int> index(d, 0);
  while (true) {
    Eigen::VectorXd rho(static_cast<Eigen::Index>(d));
    for (std::size_t j = 0; j < d; ++j) {
      const Parameter& p = model.parameters()[j];
      rho(static_cast<Eigen::Index>(j)) = p.min() + (p.max() - p.min()) * index[j] / (per_axis - 1.0);
    }
    const Eigen::VectorXd w = r.basis.Values(rho);
    Eigen::MatrixXd P = Eigen::MatrixXd::Zero(r.P[0].rows(), r.P[0].cols());
    for (std::size_t k = 0; k < r.P.size(); ++k) P += w(static_cast<Eigen::Index>(k)) * r.P[k];
    const SmallestEigenvalue pe = SmallestSymmetricEigenvalue(P);
    out.p_min = std::min(out.p_min, pe.value);
    out.p_max = std::max(out.p_max, pe.largest);
    const Eigen::MatrixXd a = A->Evaluate(rho);
    for (const Eigen::VectorXd& v : r.rate_vertices) {
      const Eigen::VectorXd dw = r.basis.RateDerivatives(rho, v);
      Eigen::MatrixXd dP = Eigen::MatrixXd::Zero(P.rows(), P.cols());
      for (std::size_t k = 0; k < r.P.size(); ++k) dP += dw(static_cast<Eigen::Index>(k)) * r.P[k];
      const Eigen::MatrixXd M = -(a.transpose() * P + P * a + 2.0 * decay * P + dP);
      out.margin = std::min(out.margin, SmallestSymmetricEigenvalue(M).value);
    }
    std::size_t j = d;
    while (j > 0 && index[j - 1] == per_axis - 1) index[--j] = 0;
    if (j == 0) return out;
    ++index[j - 1];
  }
}

TEST(BoxPolyaTest, CertifiedMarginHoldsAtDensePointsOnBothBackends) {
  struct Case {
    const char* file;
    const char* lyapunov;
    int polya;
    double decay;
    int per_axis;
  };
  for (const Case& c : {Case{"spring.json", "affine", 0, 0.0, 2001}, Case{"spring.json", "poly:2", 1, 0.05, 2001},
                        Case{"affine_two_parameter.json", "affine", 0, 0.0, 61},
                        Case{"affine_two_parameter.json", "poly:2", 2, 0.0, 61},
                        Case{"pumped_oscillator.json", "poly:2", 0, 0.0, 2001}}) {
    const LpvProblem problem = Problem(c.file);
    CertifyOptions options = BoxOptions(c.lyapunov, c.polya);
    options.decay_rate = c.decay;
    double t_ipopt = 0.0;
    for (const auto& solver : Backends()) {
      const CertifyReport r = CertifyModel(problem.model, *solver, options);
      ASSERT_EQ(r.verdict, Verdict::kFeasible) << c.file << " " << c.lyapunov << " " << solver->name() << ": " << r.summary;
      EXPECT_EQ(r.guarantee, CertificateGuarantee::kWholeSetBoxPolya);
      const Dense dense = DenseCheck(problem.model, r, c.per_axis, c.decay);
      EXPECT_GE(dense.margin, r.margin) << c.file << " " << c.lyapunov << " " << solver->name();
      EXPECT_GE(dense.p_min, r.p_min) << c.file;
      EXPECT_LE(dense.p_max, r.p_max) << c.file;
      // Both backends solve the same margin problem: the same optimum to
      // the solvers' tolerance.
      if (solver->name() == std::string("csdp")) {
        EXPECT_NEAR(r.lmi_margin, t_ipopt, 1e-5 * std::max(1.0, std::abs(t_ipopt))) << c.file << " " << c.lyapunov;
      } else {
        t_ipopt = r.lmi_margin;
      }
    }
  }
}

TEST(BoxPolyaTest, HigherPolyaOrderNeverLowersTheOptimum) {
  // Degree elevation writes each coefficient of degree D + 1 as a convex
  // combination of those of degree D: for a fixed P the least coefficient
  // cannot fall, so neither can the optimum t*.
  const LpvProblem problem = Problem("affine_two_parameter.json");
  const std::unique_ptr<LmiSolver> solver = MakeIpoptSolver();
  double previous = -1e300;
  for (int order = 0; order <= 3; ++order) {
    const CertifyReport r = CertifyModel(problem.model, *solver, BoxOptions("poly:2", order));
    ASSERT_EQ(r.verdict, Verdict::kFeasible) << r.summary;
    EXPECT_GE(r.lmi_margin, previous - 1e-7) << "order " << order;
    previous = r.lmi_margin;
  }
}

TEST(BoxPolyaTest, AClassWithoutLyapunovFunctionIsProvenInfeasibleAtSamples) {
  // The inverse-mass oscillator at |q'| <= 25 has no constant, affine or
  // quadratic P (see its file); the relaxation fails and the necessary
  // conditions at samples carry a verified certificate.
  const LpvProblem problem = Problem("inverse_mass_oscillator.json");
  for (const auto& solver : Backends()) {
    for (const char* lyapunov : {"constant", "affine"}) {
      const CertifyReport r = CertifyModel(problem.model, *solver, BoxOptions(lyapunov));
      EXPECT_EQ(r.verdict, Verdict::kInfeasible) << solver->name() << " " << lyapunov << ": " << r.summary;
      EXPECT_TRUE(r.lmi_verdict.certificate.passed) << r.lmi_verdict.summary;
      EXPECT_EQ(r.guarantee, CertificateGuarantee::kNone);
    }
  }
}

TEST(BoxPolyaTest, RefusesWhatItDoesNotTake) {
  const std::unique_ptr<LmiSolver> solver = MakeIpoptSolver();
  EXPECT_THROW(CertifyModel(Problem("polytope_two_vertex.json").model, *solver, BoxOptions("affine")), InputError);
  EXPECT_THROW(CertifyModel(Problem("gridded_pitch_axis.json").model, *solver, BoxOptions("affine")), InputError);
  EXPECT_THROW(CertifyModel(Problem("spring.json").model, *solver, BoxOptions("basis:rho^2")), InputError);
  EXPECT_FALSE(BoxPolyaApplies(Problem("gridded_pitch_axis.json").model));
  EXPECT_TRUE(BoxPolyaApplies(Problem("spring.json").model));
  // Too many coefficients: refused before any work, naming the limit.
  const ParameterSet four({Parameter("a", "", 0, 1, std::nullopt, RateBound::Symmetric(1.0)),
                           Parameter("b", "", 0, 1, std::nullopt, RateBound::Symmetric(1.0)),
                           Parameter("c", "", 0, 1, std::nullopt, RateBound::Symmetric(1.0)),
                           Parameter("e", "", 0, 1, std::nullopt, RateBound::Symmetric(1.0))});
  const LyapunovBasis big = MakeLyapunovBasis(LyapunovClass::Parse("poly:4"), four);
  try {
    BuildBoxPolyaData({{{1, 0, 0, 0}, Scalar(-1.0)}}, four, big, 6, 0.0, RateVertices(big, four));
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("too many Bernstein coefficients"), std::string::npos) << e.what();
  }
  const LyapunovBasis constant = MakeLyapunovBasis(LyapunovClass::Parse("constant"), four);
  EXPECT_THROW(BuildBoxPolyaData({{{1, 0, 0, 0}, Scalar(-1.0)}}, four, constant, 13, 0.0, {Eigen::VectorXd::Zero(4)}),
               InputError);
  // A check with the wrong number of P_k.
  const BoxPolyaData data =
      BuildBoxPolyaData({{{1, 0, 0, 0}, Scalar(-1.0)}}, four, constant, 0, 0.0, {Eigen::VectorXd::Zero(4)});
  EXPECT_THROW(CheckBoxPolyaCertificate(data, {}), std::invalid_argument);
}

}  // namespace
}  // namespace lpv
