// Runs the built `lpv gain`: the docs/formats.md keys "verdict" and "gamma",
// agreement with the library call, and exit status 2 for bad usage/input.
#include <gtest/gtest.h>

#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "lpv/analysis/l2_gain.h"
#include "lpv/lmi/ipopt_solver.h"
#include "lpv/model/problem_file.h"
#include "lpv/schedule/gain_table.h"
#include "tests/support/hinf_reference.h"
#include "tests/support/cli_runner.h"

namespace lpv {
namespace {

using ::lpv::testing_support::CliResult;
using ::lpv::testing_support::ProblemPath;
using ::lpv::testing_support::RunLpv;

TEST(GainCommandTest, JsonHasVerdictAndGamma) {
  const CliResult r = RunLpv("gain " + ProblemPath("spring.json") + " --lyapunov affine --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j.contains("verdict") && j.contains("gamma")) << r.out;
  auto solver = MakeIpoptSolver();
  L2GainOptions options;
  options.lyapunov = LyapunovClass::Parse("affine");
  const L2GainReport expected = L2GainModel(LoadProblemFile(ProblemPath("spring.json")).model, *solver, options);
  EXPECT_EQ(j["verdict"], VerdictName(expected.verdict));
  EXPECT_DOUBLE_EQ(j["gamma"].get<double>(), expected.gamma);
  // Infeasible (no common quadratic Lyapunov function): gamma is null.
  const CliResult p = RunLpv("gain " + ProblemPath("polytope_two_vertex.json") + " --json");
  ASSERT_EQ(p.status, 0) << p.err;
  const nlohmann::json k = nlohmann::json::parse(p.out);
  EXPECT_EQ(k["verdict"], "infeasible");
  EXPECT_TRUE(k["gamma"].is_null());
}

// Issue 24 item 9: --table bounds the closed loop's gain (A - Bu K, B,
// C - Du K, D with the table's K as the runtime interpolates it): the same
// figure `lpv synthesize --l2` certifies for the table it writes, and, by an
// independent route, at least every frozen loop's H-infinity norm at the
// table's nodes (a frozen parameter is an admissible trajectory;
// Hamiltonian bisection, relative accuracy 1e-10).
TEST(GainCommandTest, TableBoundsTheClosedLoopsGain) {
  const std::string model = ProblemPath("synthesis/scheduled_oscillator_l2.json");
  const std::string table = testing_support::ScratchPath("l2_table.json");
  const CliResult s = RunLpv("synthesize " + model + " --l2 --table-out " + table + " --json");
  ASSERT_EQ(s.status, 0) << s.err;
  const double synthesized = nlohmann::json::parse(s.out)["l2"]["gamma"].get<double>();
  const CliResult r = RunLpv("gain " + model + " --table " + table + " --quiet --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["verdict"], "feasible") << r.out;
  EXPECT_EQ(j["table"], table);
  // The same LMI on the same loop: equal to the solver's rounding.
  EXPECT_NEAR(j["gamma"].get<double>(), synthesized, 1e-8 * synthesized);
  const LpvModel plant = LoadProblemFile(model).model;
  const GainTable gains = GainTable::Load(table);
  double frozen = 0.0;
  ASSERT_EQ(gains.nodes().size(), 3u);  // the file's grid 0, 0.5, 1
  for (std::size_t k = 0; k < 3; ++k) {
    const Eigen::VectorXd at = Eigen::VectorXd::Constant(1, 0.5 * static_cast<double>(k));
    const Eigen::MatrixXd& K = gains.node(k).K;
    frozen = std::max(frozen, testing::HinfNorm(plant.a().Evaluate(at) - plant.bu().Evaluate(at) * K,
                                                plant.b().Evaluate(at), plant.c().Evaluate(at) - plant.du().Evaluate(at) * K));
  }
  EXPECT_GE(j["gamma"].get<double>(), frozen * (1.0 - 1e-9));
  // The plant alone has a different (open-loop) gain.
  const CliResult open = RunLpv("gain " + model + " --json");
  ASSERT_EQ(open.status, 0) << open.err;
  EXPECT_NE(nlohmann::json::parse(open.out)["gamma"], j["gamma"]);
  // A model without the channel, a table that does not match, a table that
  // is not one: refused.
  for (const std::string& bad : {"gain " + ProblemPath("gridded_pitch_axis.json") + " --table " + table,
                                 "gain " + model + " --table " + ProblemPath("gridded_pitch_axis_table.json"),
                                 "gain " + model + " --table " + model}) {
    const CliResult b = RunLpv(bad);
    EXPECT_EQ(b.status, 2) << bad << "\n" << b.out << b.err;
  }
  // A missing table is named first, not the model (the analysis-error
  // prefix applies only when no argument is named).
  const CliResult missing = RunLpv("gain " + model + " --table " + table + ".missing");
  EXPECT_EQ(missing.status, 2);
  EXPECT_EQ(missing.err.rfind("lpv gain: error: " + table + ".missing: ", 0), 0u) << missing.err;
  std::remove(table.c_str());
}

TEST(GainCommandTest, BadUsageExitsWithStatus2) {
  for (const std::string& args : std::vector<std::string>{
           "gain", "gain " + ProblemPath("spring.json") + " --decay 1",
           "gain " + ProblemPath("gridded_pitch_axis.json"),
           "gain " + ProblemPath("spring.json") + " --lyapunov poly:x",
           "gain " + ProblemPath("spring.json") + " --refinement-steps 41"}) {
    const CliResult r = RunLpv(args);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.out << r.err;
  }
}

}  // namespace
}  // namespace lpv
