// Tests of lpv/analysis/search.h: the bracket-and-bisect on predicates with
// a known threshold, the rate search on a family whose certificate depends
// on the rate (the certified end is feasible when re-certified, the other
// end is not), the range and decay searches, and bad targets.
#include "lpv/analysis/search.h"

#include <gtest/gtest.h>

#include <cmath>

#include "lpv/analysis/box_polya.h"
#include "lpv/core/error.h"
#include "lpv/lmi/ipopt_solver.h"
#include "lpv/model/problem_file.h"

namespace lpv {
namespace {

CertifyReport Verdictof(bool ok) {
  CertifyReport r;
  r.verdict = ok ? Verdict::kFeasible : Verdict::kInfeasible;
  return r;
}

TEST(SearchTest, BracketSearchFindsAKnownThreshold) {
  SearchOptions options;
  options.tolerance = 1e-4;
  for (double threshold : {0.0371, 0.9, 3.7, 250.0}) {
    const SearchResult r = BracketSearch([&](double v) { return Verdictof(v <= threshold); }, 1.0, 0.0, 1e4, options);
    ASSERT_TRUE(r.has_certified && r.has_not_certified) << threshold << ": " << r.summary;
    EXPECT_LE(r.certified, threshold);
    EXPECT_GT(r.not_certified, threshold);
    EXPECT_LE(r.not_certified - r.certified, 1e-4 * r.not_certified);
    EXPECT_EQ(r.evaluations, static_cast<int>(r.history.size()));
  }
  // Never certified: the lower limit is tried and the bracket has no lower end.
  const SearchResult none = BracketSearch([](double) { return Verdictof(false); }, 1.0, 0.0, 1e4, options);
  EXPECT_FALSE(none.has_certified);
  EXPECT_EQ(none.history.back().value, 0.0);
  // Always certified: grows to the limit.
  const SearchResult all = BracketSearch([](double) { return Verdictof(true); }, 1.0, 0.0, 100.0, options);
  EXPECT_TRUE(all.has_certified);
  EXPECT_FALSE(all.has_not_certified);
  EXPECT_EQ(all.certified, 100.0);
}

// A(rho) = (1 - rho) A1 + rho A2 on [0, 1] (no common quadratic Lyapunov
// function; certified with a parameter-dependent P at rate 0).
MatrixFunctionPtr Segment() {
  Eigen::MatrixXd A1(2, 2), A2(2, 2);
  A1 << 0, 1, -1, -0.4;
  A2 << 0, 1, -4, -1.2;
  return MakePolynomialFunction({{{0}, A1}, {{1}, A2 - A1}}, Eigen::VectorXd::Zero(1), Eigen::VectorXd::Ones(1));
}

TEST(SearchTest, RateSearchBracketsTheCertifiableRate) {
  const ParameterSet set({Parameter("rho", "", 0.0, 1.0, std::nullopt, RateBound::Symmetric(1.0))});
  auto solver = MakeIpoptSolver();
  SearchOptions options;
  options.certify.lyapunov = LyapunovClass::Parse("poly:2");
  options.tolerance = 0.02;
  const SearchResult r = Search(*Segment(), set, *solver, SearchTarget::Parse("rate"), options);
  ASSERT_TRUE(r.has_certified) << r.summary;
  ASSERT_TRUE(r.has_not_certified) << r.summary;
  EXPECT_LT(r.certified, r.not_certified);
  EXPECT_LE(r.not_certified - r.certified, 0.02 * r.not_certified + 1e-12);
  EXPECT_EQ(r.best.verdict, Verdict::kFeasible);
  // Re-certify both ends independently.
  CertifyOptions o = options.certify;
  const auto at = [&](double nu) {
    const ParameterSet s({Parameter("rho", "", 0.0, 1.0, std::nullopt,
                                    nu == 0.0 ? RateBound::Zero() : RateBound::Symmetric(nu))});
    return Certify(*Segment(), s, *solver, o).verdict;
  };
  EXPECT_EQ(at(r.certified), Verdict::kFeasible);
  EXPECT_NE(at(r.not_certified), Verdict::kFeasible);
  // A constant P (none exists here) certifies no rate at all.
  options.certify.lyapunov = LyapunovClass{};
  const SearchResult c = Search(*Segment(), set, *solver, SearchTarget::Parse("rate"), options);
  EXPECT_FALSE(c.has_certified) << c.summary;
}

TEST(SearchTest, WarmStartsDoNotChangeTheBracket) {
  // The warm start only moves the solver's starting point: every verdict,
  // hence the bracket, is the same with and without it.
  const ParameterSet set({Parameter("rho", "", 0.0, 1.0, std::nullopt, RateBound::Symmetric(1.0))});
  auto solver = MakeIpoptSolver();
  SearchOptions options;
  options.certify.lyapunov = LyapunovClass::Parse("poly:2");
  options.tolerance = 0.02;
  const SearchResult warm = Search(*Segment(), set, *solver, SearchTarget::Parse("rate"), options);
  options.warm_start = false;
  const SearchResult cold = Search(*Segment(), set, *solver, SearchTarget::Parse("rate"), options);
  ASSERT_EQ(warm.history.size(), cold.history.size());
  for (std::size_t k = 0; k < warm.history.size(); ++k) {
    EXPECT_EQ(warm.history[k].value, cold.history[k].value);
    EXPECT_EQ(warm.history[k].verdict, cold.history[k].verdict);
  }
}

TEST(SearchTest, RangeAndDecaySearches) {
  auto solver = MakeIpoptSolver();
  const LpvProblem spring = LoadProblemFile(std::string(LPV_SOURCE_DIR) + "/problems/spring.json");
  SearchOptions options;
  options.tolerance = 0.01;
  // Decay: bounded above by the slowest frozen mode (-0.25 1/s for the spring).
  const SearchResult d = SearchModel(spring.model, *solver, SearchTarget::Parse("decay"), options);
  ASSERT_TRUE(d.has_certified) << d.summary;
  EXPECT_GT(d.certified, 0.0);
  EXPECT_LE(d.certified, 0.25);
  ASSERT_TRUE(d.has_not_certified);
  // Range of the segment's parameter about its nominal 0.5 with a constant
  // P: at s -> 0 the set is one Hurwitz matrix (certified); at s = 1 the
  // segment has no common P.
  const ParameterSet set({Parameter("rho", "", 0.0, 1.0, std::nullopt, RateBound())});
  const SearchResult range = Search(*Segment(), set, *solver, SearchTarget::Parse("range:rho"), options, true);
  ASSERT_TRUE(range.has_certified) << range.summary;
  ASSERT_TRUE(range.has_not_certified);
  EXPECT_GT(range.certified, 0.0);
  EXPECT_LT(range.certified, 1.0);
}

TEST(SearchTest, BoxPolyaConditionsDriveRateSearchesOfPolynomialModels) {
  // pumped_oscillator.json: A affine in k, one parameter. An affine or
  // quadratic P makes the derivative condition quadratic or cubic in k.
  // Its Bernstein coefficients are sufficient conditions, so the certified
  // rate lies below the sampled LMI's limit (the refinement's "not
  // certified" end, where the sampled LMI is infeasible), and degree
  // elevation (the Polya order) moves it up towards that limit. Measured
  // (tolerance 1e-3): affine 1.058 (order 0), 1.129 (order 4) against the
  // refinement's 1.21; poly:2 1.197, 1.438 against 1.79.
  const LpvProblem problem = LoadProblemFile(std::string(LPV_SOURCE_DIR) + "/problems/pumped_oscillator.json");
  auto solver = MakeIpoptSolver();
  for (const char* lyapunov : {"affine", "poly:2"}) {
    SearchOptions options;
    options.certify.lyapunov = LyapunovClass::Parse(lyapunov);
    options.tolerance = 1e-2;
    const SearchResult refined = SearchModel(problem.model, *solver, SearchTarget::Parse("rate"), options);
    ASSERT_TRUE(refined.has_not_certified) << refined.summary;
    options.certify.box_conditions = CertifyOptions::BoxConditions::kPolya;
    const SearchResult box = SearchModel(problem.model, *solver, SearchTarget::Parse("rate"), options);
    ASSERT_TRUE(box.has_certified && box.has_not_certified) << box.summary;
    EXPECT_EQ(box.best.guarantee, CertificateGuarantee::kWholeSetBoxPolya) << lyapunov;
    EXPECT_LE(box.certified, refined.not_certified) << lyapunov << ": " << box.summary;
    options.certify.polya_order = 4;
    const SearchResult elevated = SearchModel(problem.model, *solver, SearchTarget::Parse("rate"), options);
    EXPECT_GT(elevated.certified, 1.03 * box.certified) << lyapunov << ": " << elevated.summary;
    EXPECT_LE(elevated.certified, refined.not_certified) << lyapunov << ": " << elevated.summary;
    options.certify.polya_order = 0;
    // The bracket's ends, re-certified with the box conditions.
    CertifyOptions at = options.certify;
    const ParameterSet& set = problem.model.parameters();
    auto with_rate = [&](double nu) {
      std::vector<Parameter> list = set.parameters();
      const Parameter& p = list[0];
      list[0] = Parameter(p.name(), p.unit(), p.min(), p.max(), p.nominal(), RateBound::Symmetric(nu), p.grid());
      return ParameterSet(list);
    };
    const auto terms = problem.model.a().terms();
    EXPECT_EQ(CertifyBoxPolynomial(terms, with_rate(box.certified), *solver, at).verdict, Verdict::kFeasible);
    EXPECT_NE(CertifyBoxPolynomial(terms, with_rate(box.not_certified), *solver, at).verdict, Verdict::kFeasible);
  }
  // Through the function-only entry point the conditions cannot be formed.
  SearchOptions options;
  options.certify.box_conditions = CertifyOptions::BoxConditions::kPolya;
  EXPECT_THROW(Search(*MakeFunction(problem.model.a(), 1), problem.model.parameters(), *solver,
                      SearchTarget::Parse("rate"), options),
               InputError);
}

TEST(SearchTest, ConstantPWeightRateSearchOfAPolytopeTakesOneEvaluation) {
  // A constant P on a polytope has no rate term: one certification decides
  // every weight rate. feasp_polytope.json is quadratically stable (its
  // catalog test), polytope_two_vertex.json has no common P.
  auto solver = MakeIpoptSolver();
  const std::string dir = std::string(LPV_SOURCE_DIR) + "/problems/";
  const SearchResult yes = SearchModel(LoadProblemFile(dir + "catalog/feasp_polytope.json").model, *solver,
                                       SearchTarget::Parse("rate"), {});
  EXPECT_EQ(yes.evaluations, 1) << yes.summary;
  EXPECT_TRUE(yes.rate_independent);
  ASSERT_TRUE(yes.has_certified) << yes.summary;
  EXPECT_EQ(yes.certified, SearchOptions{}.upper_limit);
  const SearchResult no = SearchModel(LoadProblemFile(dir + "polytope_two_vertex.json").model, *solver,
                                      SearchTarget::Parse("rate"), {});
  EXPECT_EQ(no.evaluations, 1) << no.summary;
  EXPECT_FALSE(no.has_certified);
  EXPECT_TRUE(no.has_not_certified && no.not_certified == 0.0) << no.summary;
}

TEST(SearchTest, RejectsBadTargets) {
  EXPECT_THROW(SearchTarget::Parse("speed"), InputError);
  EXPECT_THROW(SearchTarget::Parse("rate:"), InputError);
  EXPECT_EQ(SearchTarget::Parse("range:th1").parameter, "th1");
  auto solver = MakeIpoptSolver();
  const ParameterSet set({Parameter("rho", "", 0.0, 1.0, std::nullopt, RateBound())});
  EXPECT_THROW(Search(*Segment(), set, *solver, SearchTarget::Parse("rate:nope"), {}), InputError);
  const LpvProblem poly = LoadProblemFile(std::string(LPV_SOURCE_DIR) + "/problems/polytope_two_vertex.json");
  EXPECT_THROW(SearchModel(poly.model, *solver, SearchTarget::Parse("rate:alpha1"), {}), InputError);
  SearchOptions bad;
  bad.tolerance = 0.0;
  EXPECT_THROW(Search(*Segment(), set, *solver, SearchTarget::Parse("rate"), bad), InputError);
}

}  // namespace
}  // namespace lpv
