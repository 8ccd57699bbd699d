// Runs the built `lpv export-sdpa` (tests/support/cli_runner.h): the SDPA
// file it writes for the example problems (header, and byte-equality with the
// in-process export of the same built LMI), the Debian `csdp` binary's
// optimum of that file against the in-process CSDP solve, the summary line,
// and the exit statuses of docs/cli.md (2 for usage errors and bad input).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "lpv/analysis/quadratic_stability.h"
#include "lpv/lmi/csdp_solver.h"
#include "lpv/lmi/lmi_solver.h"
#include "lpv/lmi/sdpa_export.h"
#include "lpv/model/problem_file.h"
#include "tests/support/number_after.h"
#include "tests/support/cli_runner.h"

namespace lpv {
namespace {

using ::lpv::testing_support::CliResult;
using ::lpv::testing_support::ReadTextFile;
using ::lpv::testing_support::RunLpv;
using ::lpv::testing_support::ScratchPath;
using ::testing::HasSubstr;

std::string ProblemPath(const std::string& name) {
  return std::string(LPV_SOURCE_DIR) + "/problems/" + name;
}
std::string Quoted(const std::string& s) { return "'" + s + "'"; }

CliResult Export(const std::string& arguments) { return RunLpv("export-sdpa " + arguments); }

bool Exists(const std::string& path) { return std::ifstream(path).good(); }

// The data lines of an SDPA sparse file: comment lines (starting with '"' or
// '*') skipped.
std::vector<std::string> DataLines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '"' || line[0] == '*') continue;
    lines.push_back(line);
  }
  return lines;
}

// In-process: the LMI the command builds for `file` with `options`.
QuadraticStabilityLmi BuiltLmi(const std::string& file, const QuadraticStabilityOptions& options) {
  const LpvProblem problem = LoadProblemFile(file);
  return BuildQuadraticStabilityLmi(ConstantLyapunovPoints(problem.model, problem.source), options);
}

TEST(ExportSdpaCommandTest, PolytopeFileHasTheSdpaHeaderOfTheQuadraticStabilityLmi) {
  const std::string out = ScratchPath("polytope.dat-s");
  const CliResult r = Export(Quoted(ProblemPath("polytope_two_vertex.json")) + " " + Quoted(out));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out, "2 points, n = 2, guarantee whole-set, wrote " + out + "\n");
  EXPECT_EQ(r.err, "");
  const std::string text = ReadTextFile(out);
  const std::vector<std::string> lines = DataLines(text);
  ASSERT_GE(lines.size(), 4u) << text;
  // n = 2: constraints (SDPA's m) = n(n+1)/2 + 1 = 4 scalars of P and t;
  // blocks: P >= I, P <= kappa I, two vertices, t <= 1.
  EXPECT_EQ(lines[0], "4");
  EXPECT_EQ(lines[1], "5");
  EXPECT_EQ(lines[2], "2 2 2 2 1");
  EXPECT_EQ(lines[3], "0 0 0 -1");  // minimise -t
  // The same text as the in-process export of the same built problem.
  std::ostringstream expected;
  WriteSdpaSparse(BuiltLmi(ProblemPath("polytope_two_vertex.json"), {}).problem, expected);
  EXPECT_EQ(text, expected.str());
  std::remove(out.c_str());
}

TEST(ExportSdpaCommandTest, OptionsReachTheExportedProblem) {
  const std::string out = ScratchPath("spring.dat-s");
  const CliResult r = Export(Quoted(ProblemPath("spring.json")) + " " + Quoted(out) +
                             " --decay 0.25 --condition-bound=50");
  ASSERT_EQ(r.status, 0) << r.err;
  QuadraticStabilityOptions options;
  options.decay_rate = 0.25;
  options.condition_bound = 50.0;
  std::ostringstream expected;
  WriteSdpaSparse(BuiltLmi(ProblemPath("spring.json"), options).problem, expected);
  EXPECT_EQ(ReadTextFile(out), expected.str());
  std::ostringstream defaults;
  WriteSdpaSparse(BuiltLmi(ProblemPath("spring.json"), {}).problem, defaults);
  EXPECT_NE(ReadTextFile(out), defaults.str());
  std::remove(out.c_str());
}

TEST(ExportSdpaCommandTest, GriddedFileSaysGridPointsOnly) {
  const std::string out = ScratchPath("gridded.dat-s");
  const CliResult r = Export(Quoted(ProblemPath("gridded_pitch_axis.json")) + " " + Quoted(out));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out, "6 points, n = 2, guarantee grid-points-only, wrote " + out + "\n");
  const std::vector<std::string> lines = DataLines(ReadTextFile(out));
  ASSERT_GE(lines.size(), 3u);
  EXPECT_EQ(lines[1], "9");  // 2 + 6 grid points + 1
  EXPECT_EQ(lines[2], "2 2 2 2 2 2 2 2 1");
  std::remove(out.c_str());
}

TEST(ExportSdpaCommandTest, JsonSummaryHasTheCountsAndNames) {
  const std::string out = ScratchPath("spring_json.dat-s");
  const CliResult r = Export(Quoted(ProblemPath("spring.json")) + " " + Quoted(out) + " --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("points"), 2);
  EXPECT_EQ(j.at("n"), 2);
  EXPECT_EQ(j.at("guarantee"), "whole-set");
  EXPECT_EQ(j.at("output"), out);
  EXPECT_EQ(j.at("decay"), 0.0);
  EXPECT_EQ(j.at("condition_bound"), 1e4);
  EXPECT_EQ(j.at("point_names"), nlohmann::json::array({"corner (rho=0)", "corner (rho=1)"}));
  std::remove(out.c_str());
}

// Path of the csdp program on PATH, if any.
std::optional<std::string> CsdpPath() {
  FILE* pipe = ::popen("command -v csdp 2>/dev/null", "r");
  if (pipe == nullptr) return std::nullopt;
  char buffer[4096] = {0};
  const bool got = std::fgets(buffer, sizeof(buffer), pipe) != nullptr;
  const int rc = ::pclose(pipe);
  if (!got || rc != 0) return std::nullopt;
  std::string path = buffer;
  while (!path.empty() && (path.back() == '\n' || path.back() == '\r')) path.pop_back();
  if (path.empty()) return std::nullopt;
  return path;
}

using testing::NumberAfter;

bool RelativelyClose(double a, double b, double tolerance) {
  return std::fabs(a - b) <= tolerance * std::max({1.0, std::fabs(a), std::fabs(b)});
}

// csdp reads the SDPA primal (minimise c'x, sum x_k F_k - F_0 >= 0; see
// lpv/lmi/sdpa_export.h) as its own dual min a'y with y = x; its "Dual
// objective value" a'y is then our objective c'x at its solution and its
// "Primal objective value" tr(F_0 X) the value of the dual SDP; both
// approximate the minimum of -t, i.e. -t*. The in-process backend reports
// the same two numbers as primal_objective (c'x) and dual_objective.
// Tolerance 1e-6 relative: both stop at 1e-8 relative gap and infeasibility,
// and csdp prints 8 significant digits (5e-8 relative rounding).
// With the default kappa = 1e4 the constant kappa I makes that 1e-8 relative
// to |C|_F = 1.4e4, so each solver's two objectives differ by up to ~1e-4
// (measured on the polytope: 0.42665713 vs 0.42663552): like quantities are
// compared there. With `self_consistent` (a small kappa) each solver's
// primal and dual objectives must also agree to 1e-6.
void ExpectCsdpBinaryAgrees(const std::string& csdp, const std::string& file,
                            const std::string& options_text,
                            const QuadraticStabilityOptions& options, const std::string& tag,
                            bool self_consistent) {
  const std::string out = ScratchPath(tag + ".dat-s");
  const CliResult r = Export(Quoted(file) + " " + Quoted(out) + " " + options_text);
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string log = out + ".log";
  const std::string command =
      Quoted(csdp) + " " + Quoted(out) + " " + Quoted(out + ".sol") + " >" + Quoted(log) + " 2>&1";
  const int rc = std::system(command.c_str());
  const std::string text = ReadTextFile(log);
  ASSERT_TRUE(WIFEXITED(rc) && WEXITSTATUS(rc) == 0) << command << "\n" << text;
  const double binary_primal = NumberAfter(text, "Primal objective value:").value_or(std::nan(""));
  const double binary_dual = NumberAfter(text, "Dual objective value:").value_or(std::nan(""));

  const QuadraticStabilityLmi lmi = BuiltLmi(file, options);
  const LmiSolution solution = MakeCsdpSolver()->Solve(lmi.problem, {});
  ASSERT_EQ(solution.status, SolverStatus::kSolved) << solution.raw_status;
  const double t = lmi.problem.VariableValue(lmi.t, solution.x)(0, 0);
  std::printf(
      "[ %s ] csdp binary: primal %.8g, dual %.8g; in-process: c'x %.10g, dual %.10g, "
      "t %.10g\n",
      tag.c_str(), binary_primal, binary_dual, solution.primal_objective, solution.dual_objective,
      t);
  EXPECT_TRUE(RelativelyClose(binary_dual, solution.primal_objective, 1e-6))
      << binary_dual << " vs " << solution.primal_objective;
  EXPECT_TRUE(RelativelyClose(binary_primal, solution.dual_objective, 1e-6))
      << binary_primal << " vs " << solution.dual_objective;
  EXPECT_TRUE(RelativelyClose(binary_dual, -t, 1e-6)) << binary_dual << " vs t = " << t;
  if (self_consistent) {
    EXPECT_TRUE(RelativelyClose(binary_primal, binary_dual, 1e-6))
        << binary_primal << " vs " << binary_dual;
    EXPECT_TRUE(RelativelyClose(solution.primal_objective, solution.dual_objective, 1e-6))
        << solution.primal_objective << " vs " << solution.dual_objective;
  }
  for (const std::string& f : {out, out + ".sol", log}) std::remove(f.c_str());
}

// The two-vertex polytope is not quadratically stable (t* = -0.42666 with
// either kappa; with --decay 0.1, -0.72744); the spring is (t* = 1).
TEST(ExportSdpaCommandTest, CsdpBinarySolvesTheExportToTheInProcessOptimum) {
  const std::optional<std::string> csdp = CsdpPath();
  if (!csdp) GTEST_SKIP() << "csdp not on PATH";
  const std::string polytope = ProblemPath("polytope_two_vertex.json");
  ExpectCsdpBinaryAgrees(*csdp, polytope, "", {}, "polytope_default",
                         /*self_consistent=*/false);
  QuadraticStabilityOptions options;
  options.decay_rate = 0.1;
  options.condition_bound = 10.0;
  ExpectCsdpBinaryAgrees(*csdp, polytope, "--decay 0.1 --condition-bound 10", options,
                         "polytope_decay", /*self_consistent=*/true);
  QuadraticStabilityOptions spring_options;
  spring_options.condition_bound = 10.0;
  ExpectCsdpBinaryAgrees(*csdp, ProblemPath("spring.json"), "--condition-bound 10", spring_options,
                         "spring", /*self_consistent=*/true);
}

TEST(ExportSdpaCommandTest, UsageErrorsExitTwoWithAMessage) {
  const std::string file = Quoted(ProblemPath("spring.json"));
  const std::string out = ScratchPath("usage.dat-s");
  struct Case {
    std::string arguments;
    std::string message;
  };
  const std::vector<Case> cases = {
      {"", "missing FILE and OUT"},
      {file, "missing OUT"},
      {file + " " + Quoted(out) + " extra", "unexpected argument 'extra'"},
      {file + " " + Quoted(out) + " --frobnicate", "unknown option '--frobnicate'"},
      {file + " " + Quoted(out) + " --decay", "--decay needs a value"},
      {file + " " + Quoted(out) + " --decay abc", "--decay: not a finite number (got 'abc'"},
      {file + " " + Quoted(out) + " --decay 0.1x", "--decay: not a finite number (got '0.1x'"},
      {file + " " + Quoted(out) + " --decay nan", "--decay: not a finite number"},
      {file + " " + Quoted(out) + " --decay -1", "--decay must be >= 0"},
      {file + " " + Quoted(out) + " --condition-bound 1", "--condition-bound must be > 1"},
      {file + " " + Quoted(out) + " --condition-bound=inf", "--condition-bound: not a finite"},
      {file + " " + Quoted(out) + " --decay 1 --decay 2", "--decay given more than once"},
      {file + " " + Quoted(out) + " --json=1", "--json takes no value"},
  };
  for (const Case& c : cases) {
    const CliResult r = Export(c.arguments);
    EXPECT_EQ(r.status, 2) << c.arguments;
    EXPECT_THAT(r.err, HasSubstr("lpv export-sdpa: " + c.message)) << c.arguments;
    EXPECT_EQ(r.out, "") << c.arguments;
  }
  EXPECT_FALSE(Exists(out));
}

TEST(ExportSdpaCommandTest, BadInputFilesExitTwoAndWriteNothing) {
  const std::string out = ScratchPath("bad_input.dat-s");
  const std::string missing = ScratchPath("does_not_exist.json");
  const std::string malformed = ScratchPath("malformed.json");
  {
    std::ofstream f(malformed);
    f << R"({"format": "lpv-problem/1", "A": [[-1, 0]]})";
  }
  const std::string not_json = ScratchPath("not_json.json");
  {
    std::ofstream f(not_json);
    f << "{\"format\": ";
  }
  const std::string dir = std::string(LPV_SOURCE_DIR) + "/problems";
  struct Case {
    std::string file;
    std::string message;
  };
  const std::vector<Case> cases = {
      {missing, missing + ": cannot open"},
      {dir, dir + ": cannot read the problem file: the path is not a regular file"},
      {malformed, malformed + ": A"},
      {not_json, not_json},
      {ProblemPath("affine_two_parameter.json"),
       ProblemPath("affine_two_parameter.json") +
           ": A.affine: the monomial 'th3*th3' has degree 2 in 'th3'"},
  };
  for (const Case& c : cases) {
    const CliResult r = Export(Quoted(c.file) + " " + Quoted(out));
    EXPECT_EQ(r.status, 2) << c.file;
    EXPECT_THAT(r.err, HasSubstr("lpv export-sdpa: error: " + c.message)) << c.file;
    EXPECT_EQ(r.out, "") << c.file;
    EXPECT_FALSE(Exists(out)) << c.file;
  }
  std::remove(malformed.c_str());
  std::remove(not_json.c_str());
}

TEST(ExportSdpaCommandTest, UnwritableOutputExitsTwo) {
  const CliResult r = Export(Quoted(ProblemPath("spring.json")) + " /nonexistent-dir/qs.dat-s");
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.err, HasSubstr("/nonexistent-dir/qs.dat-s: OUT: cannot be written"));
  EXPECT_EQ(r.out, "");
}

}  // namespace
}  // namespace lpv
