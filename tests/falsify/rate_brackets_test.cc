// Tests of lpv/falsify/rate_brackets.h: on problems/pumped_oscillator.json
// (x'' + 0.4 x' + k x = 0, k in [1, 9]: every frozen system is stable, fast
// enough stiffness scheduling pumps energy in), every class's certified rate
// lies below the smallest falsified rate, the falsifying schedule is
// confirmed, and the falsified end is bracketed to the tolerance. A loop
// certified at every rate (the lesson's table, constant P) is not falsified.
#include "lpv/falsify/rate_brackets.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "lpv/analysis/closed_loop.h"
#include "lpv/core/error.h"
#include "lpv/lmi/csdp_solver.h"
#include "lpv/lmi/ipopt_solver.h"
#include "lpv/model/problem_file.h"
#include "lpv/schedule/gain_table.h"
#include "examples/lesson/lesson_design.h"
#include "examples/lesson/lesson_lpv.h"
#include "tests/support/cli_runner.h"

namespace lpv {
namespace {

RateBracketOptions Quick() {
  RateBracketOptions o;
  o.classes = {LyapunovClass::Parse("affine"), LyapunovClass::Parse("basis:1/k,k")};
  o.search.tolerance = 1e-2;
  o.tolerance = 0.05;
  o.falsify.max_waypoints = 2;
  o.falsify.random_starts = 2;
  return o;
}

TEST(RateBracketsTest, CertifiedRatesLieBelowTheFalsifiedRate) {
  const LpvProblem p = LoadProblemFile(testing_support::ProblemPath("pumped_oscillator.json"));
  std::unique_ptr<LmiSolver> solver = MakeIpoptSolver();
  const RateBracketReport r = RateBracketsModel(p.model, *solver, Quick());
  ASSERT_EQ(r.certified.size(), 2u);
  ASSERT_TRUE(r.has_falsified) << r.summary;
  EXPECT_TRUE(r.consistent) << r.summary;
  for (const SearchResult& s : r.certified) {
    ASSERT_TRUE(s.has_certified) << s.summary;
    EXPECT_LT(s.certified, r.falsified) << s.summary;
  }
  // Measured (docs/guide.md, "Falsification"): affine 1.21, basis:1/k,k 2.00; falsified near 2.7.
  EXPECT_GT(r.certified[1].certified, r.certified[0].certified);
  EXPECT_TRUE(r.falsified_report.found);
  EXPECT_GT(r.falsified_report.growth_rate, 0.0);
  EXPECT_GT(r.falsified_report.simulated_growth_rate, 0.0);
  // The falsified end is bracketed: a rate without a counterexample within
  // the tolerance below it (or the certified floor).
  ASSERT_TRUE(r.has_not_falsified);
  EXPECT_LE(r.falsified - r.not_falsified, 0.05 * r.falsified + 1e-12);
  // Every falsifier run at or below a certified rate found nothing.
  for (const FalsifyEvaluation& e : r.falsify_history) {
    if (e.rate <= r.certified[1].certified) {
      EXPECT_FALSE(e.found) << e.rate;
    }
  }
}

// Issue 24 item 8: a destabilising schedule found at a rate stays admissible
// at every higher rate, so once a rate is falsified every higher rate the
// search tries is falsified too (the falsifier is seeded with the schedule),
// and no rate is tried twice. Progress comes through the sink, one line per
// certification and per falsifier run.
TEST(RateBracketsTest, FalsifiedSideIsMonotoneAndNoRateIsTriedTwice) {
  const LpvProblem p = LoadProblemFile(testing_support::ProblemPath("pumped_oscillator.json"));
  std::unique_ptr<LmiSolver> solver = MakeIpoptSolver();
  RateBracketOptions o = Quick();
  o.classes = {LyapunovClass::Parse("affine")};
  o.tolerance = 0.01;  // many bisection steps near the boundary
  std::vector<std::string> lines;
  o.progress = [&lines](const std::string& line) { lines.push_back(line); };
  const RateBracketReport r = RateBracketsModel(p.model, *solver, o);
  ASSERT_TRUE(r.has_falsified) << r.summary;
  std::vector<FalsifyEvaluation> history = r.falsify_history;
  std::sort(history.begin(), history.end(), [](const FalsifyEvaluation& a, const FalsifyEvaluation& b) { return a.rate < b.rate; });
  for (std::size_t k = 1; k < history.size(); ++k) {
    EXPECT_NE(history[k].rate, history[k - 1].rate) << "rate tried twice";
    if (history[k - 1].found) {
      EXPECT_TRUE(history[k].found) << history[k - 1].rate << " then " << history[k].rate;
    }
  }
  std::size_t falsifier_lines = 0, search_lines = 0;
  for (const std::string& line : lines) {
    falsifier_lines += line.find("falsifier at") != std::string::npos ? 1 : 0;
    search_lines += line.find("search: evaluation") != std::string::npos ? 1 : 0;
  }
  EXPECT_EQ(falsifier_lines, r.falsify_history.size());
  EXPECT_EQ(search_lines, static_cast<std::size_t>(r.certified[0].evaluations));
}

TEST(RateBracketsTest, LoopsCertifiedAtEveryRateAreNotFalsified) {
  const MatrixFunctionPtr closed = lesson::LessonClosedLoop(lesson::MakeLessonGainTable(lesson::DefaultLessonNodes()));
  std::unique_ptr<LmiSolver> solver = MakeIpoptSolver();
  RateBracketOptions o;
  o.classes = {LyapunovClass::Parse("constant")};
  const RateBracketReport r = RateBrackets(*closed, lesson::LessonParameters(0.9, lesson::DefaultLessonNodes()), *solver, o);
  EXPECT_TRUE(r.consistent);
  EXPECT_FALSE(r.has_falsified);
  EXPECT_TRUE(r.falsify_history.empty());  // nothing to falsify
  RateBracketOptions bad;
  bad.tolerance = 0.0;
  EXPECT_THROW(RateBrackets(*closed, lesson::LessonParameters(0.9, lesson::DefaultLessonNodes()), *solver, bad), InputError);
}

TEST(RateBracketsTest, FrozenUnstableLoopIsFalsifiedAtRateZero) {
  // The plain interpolation of problems/interpolation's two node gains is
  // unstable for frozen rho near 0.6 (spectral abscissa about 0.26 /s): the
  // falsified end is rate 0, found by the first falsifier run (before the
  // fix the search halved the rate towards 1e-9, each run slower than the
  // last; it did not finish in 9 minutes).
  const LpvProblem p = LoadProblemFile(testing_support::ProblemPath("interpolation/two_input_oscillator.json"));
  const GainTable table = GainTable::Load(testing_support::ProblemPath("interpolation/two_input_oscillator_table.json"));
  const MatrixFunctionPtr closed = ClosedLoopFunction(p.model, table, "test");
  std::unique_ptr<LmiSolver> solver = MakeIpoptSolver();
  RateBracketOptions o = Quick();
  o.classes = {LyapunovClass::Parse("affine")};
  const RateBracketReport r = RateBrackets(*closed, p.model.parameters(), *solver, o);
  ASSERT_TRUE(r.has_falsified) << r.summary;
  EXPECT_EQ(r.falsified, 0.0);
  EXPECT_GT(r.falsified_report.growth_rate, 0.2);
  EXPECT_EQ(r.falsify_history.size(), 1u);
  EXPECT_FALSE(r.certified[0].has_certified);
  EXPECT_TRUE(r.consistent);
}

TEST(RateBracketsTest, CommandReportsBothEndsAndTheHistory) {
  const std::string csv = testing_support::ScratchPath("rates.csv");
  const auto r = testing_support::RunLpv("rates lesson --classes 'constant;affine' --json --csv " + csv);
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["classes"].size(), 2u);
  // "certified" is one JSON type, a number (or null when none; issue 24
  // item 9): the constant class holds at every rate, said by
  // rate_independent, with the largest rate tried as the number.
  for (const auto& c : j["classes"]) {
    EXPECT_TRUE(c["certified"].is_number() || c["certified"].is_null()) << c;
    EXPECT_TRUE(c["not_certified"].is_number() || c["not_certified"].is_null()) << c;
    EXPECT_TRUE(c["rate_independent"].is_boolean()) << c;
  }
  EXPECT_TRUE(j["classes"][0]["certified"].is_number());
  EXPECT_TRUE(j["classes"][0]["rate_independent"].get<bool>());
  EXPECT_TRUE(j["classes"][0]["not_certified"].is_null());
  EXPECT_FALSE(j["classes"][1]["rate_independent"].get<bool>());
  EXPECT_TRUE(j["falsified"].is_null());
  EXPECT_TRUE(j["consistent"].get<bool>());
  const std::string text = testing_support::ReadTextFile(csv);
  EXPECT_EQ(text.substr(0, text.find('\n')), "search,class,rate,outcome,value,seconds");
  EXPECT_NE(text.find("certify,affine,"), std::string::npos);
  EXPECT_EQ(testing_support::RunLpv("rates lesson --classes 'constant;bogus'").status, 2);
  EXPECT_EQ(testing_support::RunLpv("rates " + testing_support::ProblemPath("spring.json") + " --nodes 0,1").status, 2);
  EXPECT_EQ(testing_support::RunLpv("rates").status, 2);
}

}  // namespace
}  // namespace lpv
