// Runs the built `lpv certify` (tests/support/cli_runner.h): the JSON keys
// docs/formats.md requires with verdicts that match the library call, the
// report for people, the second backend, and exit status 2 for every bad
// usage or input.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <cstdio>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "lpv/analysis/certify.h"
#include "lpv/lmi/ipopt_solver.h"
#include "lpv/model/problem_file.h"
#include "tests/support/cli_runner.h"

namespace lpv {
namespace {

using ::lpv::testing_support::CliResult;
using ::lpv::testing_support::ProblemPath;
using ::lpv::testing_support::RunLpv;
using ::testing::HasSubstr;

TEST(CertifyCommandTest, JsonHasTheContractKeysAndMatchesTheLibrary) {
  for (const char* file : {"spring.json", "polytope_two_vertex.json", "gridded_pitch_axis.json"}) {
    const CliResult r = RunLpv("certify " + ProblemPath(file) + " --json");
    ASSERT_EQ(r.status, 0) << file << ": " << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    ASSERT_TRUE(j.contains("verdict") && j.contains("margin") && j.contains("frozen")) << r.out;
    auto solver = MakeIpoptSolver();
    const CertifyReport expected = CertifyModel(LoadProblemFile(ProblemPath(file)).model, *solver, {});
    EXPECT_EQ(j["verdict"], VerdictName(expected.verdict)) << file;
    EXPECT_EQ(j["frozen"], expected.frozen.stable ? "stable" : "unstable") << file;
    EXPECT_EQ(j["guarantee"], CertificateGuaranteeName(expected.guarantee)) << file;
    if (expected.verdict == Verdict::kFeasible) {
      EXPECT_GT(j["margin"].get<double>(), 0.0) << file;
      EXPECT_TRUE(j.contains("certificate")) << file;
    } else {
      EXPECT_EQ(j["margin"].get<double>(), 0.0) << file;
    }
  }
}

TEST(CertifyCommandTest, OptionsReachTheAnalysis) {
  const CliResult r = RunLpv("certify " + ProblemPath("affine_two_parameter.json") +
                             " --lyapunov=poly:2 --decay 0.01 --solver csdp --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["lyapunov"], "poly:2");
  EXPECT_EQ(j["decay"], 0.01);
  EXPECT_EQ(j["solver"], "csdp");
  EXPECT_EQ(j["verdict"], "feasible");
  // The certificate of poly:2 or of a nested poorer class (one P_k per basis
  // term either way); with --no-nested the six terms of poly:2 in two
  // parameters.
  EXPECT_EQ(j["certificate"]["P"].size(), j["certificate"]["basis"].size());
  EXPECT_GE(j["certified_decay_rate"].get<double>(), 0.01);
  const CliResult alone = RunLpv("certify " + ProblemPath("affine_two_parameter.json") +
                                 " --lyapunov=poly:2 --decay 0.01 --solver csdp --no-nested --json");
  ASSERT_EQ(alone.status, 0) << alone.err;
  EXPECT_EQ(nlohmann::json::parse(alone.out)["certificate"]["P"].size(), 6u);
}

TEST(CertifyCommandTest, GainTableClosedLoop) {
  // The interpolated closed loop A - Bu K of the pitch model and its table.
  const CliResult r = RunLpv("certify " + ProblemPath("gridded_pitch_axis.json") + " --table " +
                             ProblemPath("gridded_pitch_axis_table.json") + " --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["verdict"], "feasible");
  EXPECT_EQ(j["guarantee"], "whole-set (cell refinement)");
  EXPECT_TRUE(j.contains("loop_margins"));
  EXPECT_EQ(j["loop_margins"]["points"], j["frozen_check"]["points"]);
  // The open-loop plant certificate differs from the closed loop's.
  const nlohmann::json open = nlohmann::json::parse(RunLpv("certify " + ProblemPath("gridded_pitch_axis.json") + " --json").out);
  EXPECT_NE(open["margin"], j["margin"]);
  // A table over other coordinates is rejected (exit 2), and so is a model without Bu.
  EXPECT_EQ(RunLpv("certify " + ProblemPath("affine_two_parameter.json") + " --table " +
                   ProblemPath("gridded_pitch_axis_table.json")).status, 2);
  EXPECT_EQ(RunLpv("certify " + ProblemPath("spring.json") + " --table " +
                   ProblemPath("gridded_pitch_axis_table.json")).status, 2);
}

// The missile of the defect report (tests/data/missile): open-loop unstable
// at aoa = 0, so the loop has a lower gain margin there (the gain may drop to
// 0.27, -11.4 dB, before the loop destabilises), which the old sweep
// reported as an infinite gain margin; phase margins are distances from
// -180 degrees, in [0, 180] (it reported -169).
TEST(CertifyCommandTest, LoopMarginsOfAnOpenLoopUnstablePlant) {
  const std::string data = std::string(LPV_SOURCE_DIR) + "/tests/data/missile/";
  const CliResult r = RunLpv("certify " + data + "missile.json --table " + data + "missile_affine_table.json --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json m = nlohmann::json::parse(r.out)["loop_margins"];
  EXPECT_NEAR(m["max_lower_gain_margin"].get<double>(), 0.26966, 1e-4);
  EXPECT_TRUE(m["min_upper_gain_margin"].is_null());
  EXPECT_EQ(m["worst_gain_at"], "aoa=0");
  EXPECT_NEAR(m["min_phase_margin_deg"].get<double>(), 70.20, 0.01);
  EXPECT_GT(m["min_disk_margin"].get<double>(), 0.0);
  const nlohmann::json& at0 = m["nodes"][0]["inputs"][0];
  EXPECT_EQ(at0["open_loop_unstable_poles"], 1);
  EXPECT_NEAR(at0["lower_gain_margin_db"].get<double>(), -11.38, 0.01);
  for (const auto& node : m["nodes"]) {
    const double pm = node["inputs"][0]["phase_margin_deg"].get<double>();
    EXPECT_GE(pm, 0.0);
    EXPECT_LE(pm, 180.0);
  }
  const CliResult text = RunLpv("certify " + data + "missile.json --table " + data + "missile_affine_table.json");
  EXPECT_NE(text.out.find("-11.38 dB"), std::string::npos) << text.out;
}

// Issue 24 item 3: sizes that grew without bound. A 1000-vertex polytope
// with a constant P is evaluated vertex by vertex and reported by vertex
// number (the report: 7.9 s, 37 MB of JSON for 3000 vertices); a constant A
// of 60 states is decided by the Lyapunov equation (43.5 s before); a
// 60-state polytope is refused with its size (exit 2), not left to run for
// minutes; a slack-bounded rate term re-verifies from its evidence package.
TEST(CertifyCommandTest, SizesStayBoundedAndLargeProblemsAreRefused) {
  const std::string big = testing_support::ScratchPath("polytope_1000.json");
  {
    std::ofstream out(big);
    out << R"({"format": "lpv-problem/1", "name": "1000 vertices", "A": {"vertices": [)";
    for (int i = 0; i < 1000; ++i) {
      const double s = 0.5 * std::sin(0.37 * i), c = 0.5 * std::cos(0.11 * i);
      out << (i ? ", " : "") << "[[" << -1.0 - 0.2 * c << ", " << s << "], [" << -s << ", " << -2.0 + 0.3 * s << "]]";
    }
    out << "]}}";
  }
  const CliResult r = RunLpv("certify " + big + " --json");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_LT(r.out.size(), 1000u * 1000u) << "JSON of " << r.out.size() << " bytes";
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["verdict"], "feasible");
  const nlohmann::json& first = j["frozen_check"]["nodes"][0];
  EXPECT_EQ(first["label"], "vertex 1");
  ASSERT_EQ(first["weights"].size(), 1u);
  EXPECT_EQ(first["weights"][0]["vertex"], 1);
  std::remove(big.c_str());

  const std::string data = std::string(LPV_SOURCE_DIR) + "/tests/data/";
  const CliResult lti = RunLpv("certify " + data + "minus_identity_60.json --json");
  ASSERT_EQ(lti.status, 0) << lti.err;
  const nlohmann::json l = nlohmann::json::parse(lti.out);
  EXPECT_EQ(l["verdict"], "feasible");
  EXPECT_EQ(l["solver"], "lyapunov-equation");
  EXPECT_NEAR(l["certified_decay_rate"].get<double>(), 1.0, 1e-9);  // dx/dt = -x

  const std::string wide = testing_support::ScratchPath("polytope_60_states.json");
  {
    std::ofstream out(wide);
    out << R"({"format": "lpv-problem/1", "name": "60 states", "A": {"vertices": [)";
    for (int v = 0; v < 2; ++v) {
      out << (v ? ", " : "") << "[";
      for (int i = 0; i < 60; ++i) {
        out << (i ? ", " : "") << "[";
        for (int k = 0; k < 60; ++k) out << (k ? ", " : "") << (i == k ? -1.0 - v : (k == i + 1 ? 0.1 : 0.0));
        out << "]";
      }
      out << "]";
    }
    out << "]}}";
  }
  const CliResult refused = RunLpv("certify " + wide);
  EXPECT_EQ(refused.status, 2);
  EXPECT_NE(refused.err.find("1831 decision scalars"), std::string::npos) << refused.err;
  // The refusal names the file (issue 24 item 10: "certify: size: ..."
  // named only the stage).
  EXPECT_NE(refused.err.find(wide + ": "), std::string::npos) << refused.err;
  std::remove(wide.c_str());

  // A 10^6-node grid with an affine P is refused for its block count before
  // the frozen analysis visits its nodes (which took ~40 s first): the
  // refusal names the file; timed by the test's own limit, not asserted.
  const std::string grid = testing_support::ScratchPath("grid_3x100.json");
  {
    std::ofstream out(grid);
    std::string axis;
    for (int i = 0; i < 100; ++i) axis += (i ? ", " : "") + std::to_string(i / 99.0);
    out << R"({"format": "lpv-problem/1", "name": "huge grid", "parameters": [)";
    for (const char* name : {"a", "b", "c"}) {
      out << (name[0] == 'a' ? "" : ", ") << R"({"name": ")" << name << R"(", "min": 0, "max": 1, "rate": 0.5, "grid": [)"
          << axis << "]}";
    }
    out << R"(], "A": {"affine": {"1": [[-1, 0], [0, -1]], "a": [[0, 0.1], [0, 0]]}}})";
  }
  const CliResult huge = RunLpv("certify " + grid + " --lyapunov affine");
  EXPECT_EQ(huge.status, 2);
  EXPECT_NE(huge.err.find(grid + ": certify: size: the LMI would have 8000000 blocks"), std::string::npos) << huge.err;
  std::remove(grid.c_str());

  const std::string dir = testing_support::ScratchPath("slack_evidence");
  std::filesystem::remove_all(dir);
  const CliResult slack = RunLpv("certify " + data + "poly6.json --lyapunov affine --rate-term slack --evidence " + dir + " --json");
  ASSERT_EQ(slack.status, 0) << slack.err;
  const nlohmann::json sj = nlohmann::json::parse(slack.out);
  EXPECT_EQ(sj["verdict"], "feasible");
  EXPECT_TRUE(sj["certificate"].contains("rate_slack"));
  const CliResult v = RunLpv("verify " + dir + " --json");
  EXPECT_EQ(v.status, 0) << v.err;
  EXPECT_EQ(nlohmann::json::parse(v.out)["verified"], true) << v.out;
  std::filesystem::remove_all(dir);
}

TEST(CertifyCommandTest, HumanReportNamesVerdictGuaranteeAndFrozenCheck) {
  const CliResult r = RunLpv("certify " + ProblemPath("spring.json"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("certify 'spring with scheduled stiffness': feasible"));
  EXPECT_THAT(r.out, HasSubstr("guarantee: whole-set (vertex convexity)"));
  EXPECT_THAT(r.out, HasSubstr("frozen: stable"));
  // The modes at the nodes: spring.json's A(rho) = [[0, 1], [-(2 + rho), -0.5]]
  // has lambda = -0.25 +- i sqrt(2 + rho - 0.0625): at rho = 0, wn = sqrt(2)
  // and zeta = 0.25 / sqrt(2).
  EXPECT_THAT(r.out, HasSubstr("modes at rho=0: -0.25 +- 1.392i (zeta 0.177, wn 1.414 rad/s)"));
  const nlohmann::json j = nlohmann::json::parse(RunLpv("certify " + ProblemPath("spring.json") + " --json").out);
  const nlohmann::json& node = j["frozen_check"]["nodes"][0];
  ASSERT_EQ(node["modes"].size(), 2u);
  EXPECT_NEAR(node["modes"][0]["natural_frequency"].get<double>(), std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(node["modes"][0]["damping"].get<double>(), 0.25 / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(std::abs(node["modes"][0]["im"].get<double>()), std::sqrt(2.0 - 0.0625), 1e-12);
  // --quiet is accepted as by the other long-running commands (certify has
  // no progress to silence): the same report (up to the solve's seconds).
  const CliResult quiet = RunLpv("certify " + ProblemPath("spring.json") + " --quiet");
  ASSERT_EQ(quiet.status, 0) << quiet.err;
  EXPECT_EQ(quiet.out.substr(0, quiet.out.find("LMI:")), r.out.substr(0, r.out.find("LMI:")));
  EXPECT_EQ(quiet.err, "");
}

TEST(CertifyCommandTest, BoxPolyaConditionsCertifyWithoutSamplingAndReverify) {
  const std::string dir = testing_support::ScratchPath("ev_box_polya");
  std::filesystem::remove_all(dir);
  const CliResult r = RunLpv("certify " + ProblemPath("affine_two_parameter.json") +
                             " --lyapunov affine --whole-set polya --polya 1 --evidence " + dir + " --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["verdict"], "feasible");
  EXPECT_EQ(j["guarantee"], "whole-set (Bernstein coefficients on the box)");
  EXPECT_GT(j["bernstein_coefficients"].get<int>(), 0);
  EXPECT_EQ(j["whole_set"]["outcome"], "not run");
  // lpv verify recomputes the coefficients from the model and the P_k.
  const CliResult v = RunLpv("verify " + dir + " --json");
  ASSERT_EQ(v.status, 0) << v.err;
  const nlohmann::json vj = nlohmann::json::parse(v.out);
  EXPECT_TRUE(vj["verified"].get<bool>()) << vj.dump();
  EXPECT_DOUBLE_EQ(vj["margin"].get<double>(), j["margin"].get<double>());
  // A certificate matrix made indefinite fails the coefficient check itself
  // (not only the comparison with the recorded margin).
  nlohmann::json doc = nlohmann::json::parse(testing_support::ReadTextFile(dir + "/evidence.json"));
  doc["result"]["certificate"]["P"][0][0][0] = -10.0;
  std::ofstream(dir + "/evidence.json") << doc.dump();
  const CliResult tv = RunLpv("verify " + dir + " --json");
  EXPECT_EQ(tv.status, 3);
  const nlohmann::json tampered = nlohmann::json::parse(tv.out);
  EXPECT_FALSE(tampered["verified"].get<bool>()) << tampered.dump();
  const std::string why = tampered["summary"].get<std::string>();
  EXPECT_NE(why.find("NOT verified by"), std::string::npos) << why;
  EXPECT_NE(why.find("Bernstein coefficients"), std::string::npos) << why;
  EXPECT_EQ(why.find("differs from the recomputed"), std::string::npos) << why;
  // The human report counts coefficient conditions, not sample points.
  const CliResult h = RunLpv("certify " + ProblemPath("spring.json") + " --lyapunov affine --whole-set polya");
  ASSERT_EQ(h.status, 0) << h.err;
  EXPECT_THAT(h.out, HasSubstr("guarantee: whole-set (Bernstein coefficients on the box)"));
  EXPECT_THAT(h.out, HasSubstr("Bernstein coefficient conditions (no sampling)"));
}

TEST(CertifyCommandTest, FrozenInstabilityIsCountedInTheHumanReport) {
  // x' = (rho - 0.5) x on [0, 1] with 8 grid cells (65 dense points):
  // unstable on [0.5, 1], 33 points, more than the 16 the report lists.
  const std::string file = testing_support::ScratchPath("frozen_unstable_part.json");
  std::ofstream(file) << R"({"format": "lpv-problem/1", "name": "half unstable",
    "parameters": [{"name": "rho", "unit": "1", "min": 0, "max": 1, "rate": 1,
                    "grid": [0, 0.125, 0.25, 0.375, 0.5, 0.625, 0.75, 0.875, 1]}],
    "A": {"affine": {"1": [[-0.5]], "rho": [[1]]}}})";
  const CliResult r = RunLpv("certify " + file);
  ASSERT_EQ(r.status, 0) << r.err;
  const CliResult j = RunLpv("certify " + file + " --json");
  const nlohmann::json doc = nlohmann::json::parse(j.out);
  const std::size_t points = doc["frozen_check"]["points"].get<std::size_t>();
  const std::size_t unstable = doc["frozen_check"]["unstable_points"].get<std::size_t>();
  EXPECT_EQ(points, 65u);
  EXPECT_EQ(unstable, 33u);
  EXPECT_EQ(doc["frozen_check"]["unstable"].size(), 16u);  // the listed ones
  EXPECT_THAT(r.out, HasSubstr("frozen: UNSTABLE at " + std::to_string(unstable) + " of the " +
                               std::to_string(points) + " points"));
}

TEST(CertifyCommandTest, BadUsageAndInputExitWithStatus2) {
  const std::string spring = ProblemPath("spring.json");
  for (const std::string& args :
       std::vector<std::string>{"certify", "certify " + spring + " extra", "certify " + spring + " --lyapunov cubic",
        "certify " + spring + " --lyapunov poly:0", "certify " + spring + " --decay -1",
        "certify " + spring + " --decay nan", "certify " + spring + " --condition-bound 1",
        "certify " + spring + " --solver mosek", "certify " + spring + " --max-cells 0",
        "certify " + spring + " --json --json", "certify " + spring + " --bogus",
        std::string("certify /nonexistent/file.json"),
        "certify " + spring + " --polya -1", "certify " + spring + " --whole-set bernstein",
        // The box Polya conditions need a polynomial A over a box.
        "certify " + spring + " --whole-set polya --table " + ProblemPath("gridded_pitch_axis_table.json"),
        "certify " + ProblemPath("gridded_pitch_axis.json") + " --whole-set polya",
        "certify " + ProblemPath("polytope_two_vertex.json") + " --whole-set polya",
        "certify " + spring + " --whole-set polya --lyapunov basis:rho^2",
        "certify lesson --whole-set polya --no-search",
        // A search writes no evidence package: refused, not ignored.
        "search " + spring + " --over rate --evidence /tmp/lpv_search_evidence"}) {
    const CliResult r = RunLpv(args);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.out << r.err;
    EXPECT_FALSE(r.err.empty()) << args;
  }
}

}  // namespace
}  // namespace lpv
