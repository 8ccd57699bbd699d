// Runs the built `lpv search`: the JSON keys of docs/formats.md ("max",
// "bracket", "evaluations") agree with the history, and bad usage exits 2.
#include <gtest/gtest.h>

#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tests/support/cli_runner.h"

namespace lpv {
namespace {

using ::lpv::testing_support::CliResult;
using ::lpv::testing_support::ProblemPath;
using ::lpv::testing_support::RunLpv;

TEST(SearchCommandTest, JsonHasTheContractKeys) {
  const CliResult r = RunLpv("search " + ProblemPath("spring.json") + " --over decay --tol 0.01 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j.contains("max") && j.contains("bracket") && j.contains("evaluations")) << r.out;
  EXPECT_EQ(j["bracket"][0], j["max"]);
  EXPECT_LT(j["bracket"][0].get<double>(), j["bracket"][1].get<double>());
  EXPECT_EQ(j["evaluations"].get<int>(), static_cast<int>(j["history"].size()));
  EXPECT_EQ(j["over"], "decay");
  // The LMI solves: each evaluation's, summed (every evaluation solves at
  // least the margin form once).
  int solves = 0;
  for (const auto& e : j["history"]) {
    EXPECT_GE(e["solves"].get<int>(), 1);
    solves += e["solves"].get<int>();
  }
  EXPECT_EQ(j["solves"].get<int>(), solves);
  EXPECT_NE(j["summary"].get<std::string>().find(std::to_string(solves) + " LMI solve"), std::string::npos)
      << j["summary"];
  // The certified end is the largest value in the history that was feasible.
  double largest = -1.0;
  for (const auto& e : j["history"]) {
    if (e["verdict"] == "feasible") largest = std::max(largest, e["value"].get<double>());
  }
  EXPECT_EQ(largest, j["max"].get<double>());
}

TEST(SearchCommandTest, ConstantPRateSearchSaysEveryRateIsCertified) {
  const CliResult r = RunLpv("search " + ProblemPath("spring.json") + " --over rate --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["rate_independent"].get<bool>());
  EXPECT_EQ(j["evaluations"].get<int>(), 1);
  EXPECT_EQ(j["summary"].get<std::string>().rfind("certified at every rate up to the search limit", 0), 0u)
      << j["summary"];
  EXPECT_EQ(j["max"], j["bracket"][0]);
}

// Issue 24 item 10: without parameters no class has a rate term, so one
// evaluation decides every rate (it took 15 for an affine P).
TEST(SearchCommandTest, NoParametersMeansRateIndependent) {
  const std::string file = testing_support::ScratchPath("lti.json");
  testing_support::WriteTextFile(file, R"({"format": "lpv-problem/1", "name": "lti", "parameters": [],
    "A": [[-1, 0], [0, -2]]})");
  const CliResult r = RunLpv("search " + file + " --over rate --lyapunov affine --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["rate_independent"].get<bool>()) << r.out;
  EXPECT_EQ(j["evaluations"].get<int>(), 1);
  EXPECT_NE(j["summary"].get<std::string>().find("no parameters"), std::string::npos) << j["summary"];
  std::remove(file.c_str());
}

TEST(SearchCommandTest, RateOfOneParameter) {
  const CliResult r = RunLpv("search " + ProblemPath("affine_two_parameter.json") +
                             " --over rate:th3 --lyapunov affine --max-evaluations 6 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_LE(j["evaluations"].get<int>(), 6);
  EXPECT_EQ(j["over"], "rate:th3");
}

// Issue 24 item 9: --table searches the closed loop with the table's K, as
// `lpv certify --table` certifies it: the bracket's ends are certified and
// not certified by certify --table --decay (the second route), and the
// answer is the closed loop's, not the plant's.
TEST(SearchCommandTest, TableSearchesTheClosedLoopAsCertifyDoes) {
  const std::string model = ProblemPath("gridded_pitch_axis.json"), table = ProblemPath("gridded_pitch_axis_table.json");
  const CliResult r = RunLpv("search " + model + " --table " + table + " --over decay --tol 0.01 --quiet --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j["bracket"][0].is_number() && j["bracket"][1].is_number()) << r.out;
  EXPECT_EQ(j["table"], table);
  auto verdict = [&](double decay) {
    const CliResult c = RunLpv("certify " + model + " --table " + table + " --decay " + std::to_string(decay) + " --json");
    EXPECT_EQ(c.status, 0) << c.err;
    return nlohmann::json::parse(c.out)["verdict"].get<std::string>();
  };
  // std::to_string rounds to 6 decimals: step inside the bracket by 1e-5.
  EXPECT_EQ(verdict(j["bracket"][0].get<double>() - 1e-5), "feasible");
  EXPECT_NE(verdict(j["bracket"][1].get<double>() + 1e-5), "feasible");
  const CliResult plant = RunLpv("search " + model + " --over decay --tol 0.01 --quiet --json");
  ASSERT_EQ(plant.status, 0) << plant.err;
  EXPECT_NE(nlohmann::json::parse(plant.out)["max"], j["max"]);
  // A table that is not a gain table, a polytopic model, and the box Polya
  // conditions (A - Bu K is not polynomial) are refused.
  for (const std::string& bad : {"search " + model + " --table " + model + " --over decay",
                                 "search " + ProblemPath("polytope_two_vertex.json") + " --table " + table + " --over decay",
                                 "search " + model + " --table " + table + " --over decay --whole-set polya"}) {
    const CliResult b = RunLpv(bad);
    EXPECT_EQ(b.status, 2) << bad << "\n" << b.out << b.err;
  }
}

TEST(SearchCommandTest, BadUsageExitsWithStatus2) {
  const std::string spring = ProblemPath("spring.json");
  for (const std::string& args : std::vector<std::string>{
           "search", "search " + spring, "search " + spring + " --over speed",
           "search " + spring + " --over rate:nope", "search " + spring + " --over rate --tol 0",
           "search " + spring + " --over decay --decay 0.1",
           "search " + spring + " --over rate --max-evaluations 0",
           "search " + ProblemPath("polytope_two_vertex.json") + " --over range:alpha1"}) {
    const CliResult r = RunLpv(args);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.out << r.err;
  }
}

}  // namespace
}  // namespace lpv
