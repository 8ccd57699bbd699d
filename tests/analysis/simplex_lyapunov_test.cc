// Tests of lpv/analysis/simplex_lyapunov.h: the rate vertices of the simplex
// tangent box, the Polya coefficient check against a direct evaluation of
// the conditions on a dense simplex grid (soundness), and certification of
// the interval-stiffness oscillator A1 = [[0, 1], [-2, -1]],
// A2 = [[0, 1], [-2 - beta, -1]] (no common quadratic Lyapunov function for
// beta > 1 + 2 sqrt 2, robustly stable for every beta when the weights are
// time-invariant) on both backends:
//  - rate 0: certified for beta = 50 with an affine P;
//  - the largest certified rate with an affine P (Polya order 0) at beta = 5
//    is 2.676 on both backends (an independent CVXOPT computation of the
//    same relaxation gave 2.676, 1.400 and 0.892 at beta = 5, 8, 10);
//  - a higher Polya order never certifies less.
#include "lpv/analysis/simplex_lyapunov.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>

#include "lpv/analysis/search.h"
#include "lpv/core/error.h"
#include "lpv/lmi/csdp_solver.h"
#include "lpv/lmi/ipopt_solver.h"
#include "lpv/model/problem_file.h"

namespace lpv {
namespace {

std::vector<std::shared_ptr<LmiSolver>> Backends() {
  return {std::shared_ptr<LmiSolver>(MakeIpoptSolver()), std::shared_ptr<LmiSolver>(MakeCsdpSolver())};
}

LpvModel Oscillator(double beta, const std::string& rate) {
  const std::string text = R"({"format": "lpv-problem/1", "name": "oscillator", "simplex_rate": )" + rate +
                           R"(, "A": {"vertices": [[[0, 1], [-2, -1]], [[0, 1], [)" + std::to_string(-2.0 - beta) +
                           R"(, -1]]]}})";
  return ParseProblem(text, "oscillator").model;
}

CertifyOptions Affine(int polya = 0) {
  CertifyOptions o;
  o.lyapunov = LyapunovClass::Parse("affine");
  o.polya_order = polya;
  return o;
}

TEST(SimplexLyapunovTest, RateVerticesOfTheTangentBox) {
  const auto two = SimplexRateVertices(2, 0.5);
  ASSERT_EQ(two.size(), 2u);
  EXPECT_DOUBLE_EQ(two[0].sum(), 0.0);
  EXPECT_DOUBLE_EQ(two[0].cwiseAbs().maxCoeff(), 0.5);
  // N = 3: the hexagon {sum r = 0, |r_i| <= 1} has 6 vertices.
  const auto three = SimplexRateVertices(3, 1.0);
  EXPECT_EQ(three.size(), 6u);
  for (const Eigen::VectorXd& r : three) {
    EXPECT_NEAR(r.sum(), 0.0, 1e-15);
    EXPECT_LE(r.cwiseAbs().maxCoeff(), 1.0);
  }
  EXPECT_EQ(SimplexRateVertices(4, 0.0).size(), 1u);
  EXPECT_THROW(SimplexRateVertices(1, 1.0), std::invalid_argument);
}

TEST(SimplexLyapunovTest, CertifiedMarginHoldsOnADenseSimplexGrid) {
  auto solver = MakeIpoptSolver();
  const LpvModel model = Oscillator(5.0, "1.5");
  for (int polya : {0, 2}) {
    CertifyOptions options = Affine(polya);
    options.lyapunov = LyapunovClass::Parse("poly:2");
    const CertifyReport r = CertifyPolytope(model, *solver, options);
    ASSERT_EQ(r.verdict, Verdict::kFeasible) << r.summary;
    const auto& A = model.a().matrices();
    const MatrixFunctionPtr P = r.basis.Function(r.P);
    for (int k = 0; k <= 400; ++k) {
      const double a1 = k / 400.0;
      const Eigen::Vector2d alpha(a1, 1.0 - a1);
      const Eigen::MatrixXd a = a1 * A[0] + (1 - a1) * A[1];
      const Eigen::MatrixXd p = P->Evaluate(alpha);
      ASSERT_GE(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(p).eigenvalues()(0), r.p_min - 1e-12);
      for (const Eigen::VectorXd& v : r.rate_vertices) {
        Eigen::MatrixXd pdot = Eigen::MatrixXd::Zero(2, 2);
        for (std::size_t j = 0; j < 2; ++j) pdot += v(static_cast<Eigen::Index>(j)) * r.basis.DerivativeFunction(r.P, j)->Evaluate(alpha);
        const Eigen::MatrixXd m = -(a.transpose() * p + p * a + pdot);
        ASSERT_GE(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(m).eigenvalues()(0), r.margin - 1e-12)
            << "polya " << polya << " alpha1 " << a1;
      }
    }
  }
}

TEST(SimplexLyapunovTest, TimeInvariantWeightsAreCertifiedForLargeBeta) {
  for (const auto& solver : Backends()) {
    const CertifyReport r = CertifyModel(Oscillator(50.0, "0"), *solver, Affine());
    EXPECT_EQ(r.verdict, Verdict::kFeasible) << solver->name() << ": " << r.summary;
    EXPECT_EQ(r.guarantee, CertificateGuarantee::kWholeSetPolya);
    // The constant class cannot (beta > 1 + 2 sqrt 2): proven infeasible.
    EXPECT_EQ(CertifyModel(Oscillator(50.0, "0"), *solver, {}).verdict, Verdict::kInfeasible);
  }
}

TEST(SimplexLyapunovTest, LargestCertifiedRateAgreesAcrossBackendsAndPolyaOrders) {
  SearchOptions options;
  options.tolerance = 1e-3;
  options.certify = Affine(0);
  std::vector<SearchResult> results;
  for (const auto& solver : Backends()) {
    results.push_back(SearchModel(Oscillator(5.0, "1"), *solver, SearchTarget::Parse("rate"), options));
    const SearchResult& r = results.back();
    ASSERT_TRUE(r.has_certified && r.has_not_certified) << solver->name() << ": " << r.summary;
    EXPECT_LE(r.certified, 2.676 * (1 + 1e-3));
    EXPECT_GE(r.not_certified, 2.676 * (1 - 1e-3));
  }
  // The brackets of the two backends overlap.
  EXPECT_LE(results[0].certified, results[1].not_certified);
  EXPECT_LE(results[1].certified, results[0].not_certified);
  // Polya order 2 at beta = 10 certifies at least what order 0 does.
  auto solver = MakeIpoptSolver();
  options.certify = Affine(0);
  const SearchResult d0 = SearchModel(Oscillator(10.0, "1"), *solver, SearchTarget::Parse("rate"), options);
  options.certify = Affine(2);
  const SearchResult d2 = SearchModel(Oscillator(10.0, "1"), *solver, SearchTarget::Parse("rate"), options);
  ASSERT_TRUE(d0.has_certified && d2.has_certified);
  EXPECT_GE(d2.certified, d0.certified * (1 - 1e-3));
}

TEST(SimplexLyapunovTest, UnboundedWeightRatesNeedTheConstantClass) {
  auto solver = MakeIpoptSolver();
  const LpvProblem p = LoadProblemFile(std::string(LPV_SOURCE_DIR) + "/problems/catalog/feasp_polytope.json");
  // CertifyPolytope itself refuses; CertifyModel takes P constant in the
  // weights (certify_test.cc).
  EXPECT_THROW(CertifyPolytope(p.model, *solver, Affine()), InputError);
  CertifyOptions bad = Affine();
  bad.polya_order = -1;
  EXPECT_THROW(CertifyModel(Oscillator(5.0, "1"), *solver, bad), InputError);
}

TEST(SimplexLyapunovTest, RateVertexCountIsTheEnumerationsSize) {
  for (std::size_t n = 2; n <= 10; ++n) {
    EXPECT_EQ(SimplexRateVertexCount(n), static_cast<double>(SimplexRateVertices(n, 1.0).size())) << n;
  }
  EXPECT_EQ(SimplexRateVertexCount(20), 184756.0);  // binom(20, 10)
}

// The first 5 vertices of the report's 6-vertex polytope (tests/data/
// poly6.json, 6 states, |alpha'| <= 1): 30 rate vertices give 450
// coefficient conditions; the slack bound of the rate term needs 15 + 11 N.
// Both certify; the slack is sufficient only, so it certifies a decay rate
// no higher than the enumeration, and no lower than the constant P's (which
// it contains: X_j = 0, Q = P).
TEST(SimplexLyapunovTest, SlackRateTermIsPolynomialAndBetweenConstantAndExact) {
  LpvProblem problem = LoadProblemFile(std::string(LPV_SOURCE_DIR) + "/tests/data/poly6.json");
  {
    LpvModelData data;
    data.name = "5 vertices";
    std::vector<Eigen::MatrixXd> five(problem.model.a().matrices().begin(), problem.model.a().matrices().begin() + 5);
    data.a = ParameterMatrix::Polytopic(five);
    data.simplex_rate = problem.model.simplex_rate();
    problem.model = LpvModel(std::move(data));
  }
  const auto solver = std::shared_ptr<LmiSolver>(MakeIpoptSolver());
  CertifyOptions o = Affine();
  const CertifyReport automatic = CertifyModel(problem.model, *solver, o);
  ASSERT_EQ(automatic.verdict, Verdict::kFeasible) << automatic.summary;
  EXPECT_TRUE(automatic.has_rate_slack);
  EXPECT_NE(automatic.method.find("slack"), std::string::npos) << automatic.method;
  o.simplex_rate_term = CertifyOptions::SimplexRateTerm::kVertices;
  const CertifyReport exact = CertifyModel(problem.model, *solver, o);
  ASSERT_EQ(exact.verdict, Verdict::kFeasible) << exact.summary;
  EXPECT_FALSE(exact.has_rate_slack);
  CertifyOptions constant;
  const CertifyReport c = CertifyModel(problem.model, *solver, constant);
  ASSERT_EQ(c.verdict, Verdict::kFeasible);
  EXPECT_LE(automatic.certified_decay_rate, exact.certified_decay_rate * (1 + 1e-6));
  EXPECT_GE(automatic.certified_decay_rate, c.certified_decay_rate * (1 - 1e-6));
  // The slack certificate is checked from the P_k, Q, Z and X_j alone.
  const std::vector<Eigen::MatrixXd>& V = problem.model.a().matrices();
  const PolyaCheck again = CheckPolyaCertificate(V, 1, automatic.P, 0, 0.0, {}, &automatic.rate_slack);
  EXPECT_TRUE(again.passed);
  // A slack that no longer bounds the rate term fails: Q moved by 10 I, so
  // that X_j >= +-(P_j - Q) misses by about 10 for every j.
  SimplexRateSlack broken = automatic.rate_slack;
  for (Eigen::MatrixXd& q : broken.Q) q += 10.0 * Eigen::MatrixXd::Identity(q.rows(), q.cols());
  EXPECT_FALSE(CheckPolyaCertificate(V, 1, automatic.P, 0, 0.0, {}, &broken).passed);
}

TEST(SimplexLyapunovTest, TooManyPolyaConditionsAreRefusedWithTheCount) {
  const LpvProblem problem = LoadProblemFile(std::string(LPV_SOURCE_DIR) + "/tests/data/poly20.json");
  const auto solver = std::shared_ptr<LmiSolver>(MakeIpoptSolver());
  CertifyOptions o;
  o.lyapunov = LyapunovClass::Parse("poly:3");
  // poly:3 on 20 vertices: 1771 matrices P_k (129361 scalars).
  try {
    CertifyModel(problem.model, *solver, o);
    ADD_FAILURE() << "no refusal";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("129361 decision scalars"), std::string::npos) << e.what();
  }
  // Forcing the enumeration of the 184756 rate vertices: 38.8 million
  // coefficient conditions.
  o.lyapunov = LyapunovClass::Parse("affine");
  o.simplex_rate_term = CertifyOptions::SimplexRateTerm::kVertices;
  try {
    CertifyModel(problem.model, *solver, o);
    ADD_FAILURE() << "no refusal";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("coefficient conditions"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("constant class"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace lpv
