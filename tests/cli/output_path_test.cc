// Tests of lpv/cli/output_path.h through the program (issue 24 item 5): an
// output that cannot be written is refused before any work (the report:
// `lpv rates ... --csv /nonexistent/x.csv` computed for 3.5 minutes, then
// exited 2), for every command that writes one; progress goes to standard
// error, never into --json's standard output, and --quiet silences it.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/support/cli_runner.h"

namespace lpv {
namespace {

using testing_support::ProblemPath;
using testing_support::RunLpv;

TEST(OutputPathTest, UnwritableOutputsAreRefusedBeforeAnyWork) {
  const std::string pumped = ProblemPath("pumped_oscillator.json");
  const std::string pitch = ProblemPath("gridded_pitch_axis.json");
  const std::string table = ProblemPath("gridded_pitch_axis_table.json");
  // Below a regular file: no directory can hold it, even for root (who may
  // write anywhere else, so "/nonexistent/..." would be created).
  const std::string missing = ProblemPath("spring.json") + "/out";
  const std::string dir = testing_support::ScratchPath("not_empty");
  std::filesystem::create_directories(dir + "/x");
  for (const std::string& command :
       {"rates " + pumped + " --csv " + missing + ".csv", "falsify " + pumped + " --csv " + missing + ".csv",
        "simulate lesson --csv " + missing + ".csv", "campaign " + std::string(LPV_SOURCE_DIR) + "/examples/lesson/campaign.json" + " --out " + missing,
        "campaign " + std::string(LPV_SOURCE_DIR) + "/examples/lesson/campaign.json" + " --csv " + missing,
        "synthesize " + pitch + " --table-out " + missing, "certify " + pumped + " --evidence " + missing + "/a/b",
        "certify " + pumped + " --evidence " + dir, "export-sdpa " + pumped + " " + missing,
        "interpolate " + pitch + " --table " + table + " --table-out " + missing,
        "certify " + pumped + " --evidence " + ProblemPath("spring.json")}) {
    const auto start = std::chrono::steady_clock::now();
    const auto r = RunLpv(command);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    EXPECT_EQ(r.status, 2) << command << "\n" << r.err;
    EXPECT_TRUE(r.err.find("--") != std::string::npos || r.err.find("OUT") != std::string::npos)
        << command << ": the message names the option: " << r.err;
    EXPECT_LT(seconds, 5.0) << command << ": refused after the work";
  }
  std::filesystem::remove_all(dir);
}

TEST(OutputPathTest, ProgressGoesToStandardErrorAndQuietSilencesIt) {
  const std::string command = "search " + ProblemPath("pumped_oscillator.json") + " --over rate --lyapunov affine --tol 0.1";
  const auto loud = RunLpv(command + " --json");
  ASSERT_EQ(loud.status, 0) << loud.err;
  EXPECT_NO_THROW(nlohmann::json::parse(loud.out));  // standard output is only the JSON
  EXPECT_NE(loud.err.find("lpv search: search: evaluation 1"), std::string::npos) << loud.err;
  const auto quiet = RunLpv(command + " --json --quiet");
  ASSERT_EQ(quiet.status, 0);
  EXPECT_EQ(quiet.err, "");
  EXPECT_EQ(nlohmann::json::parse(quiet.out)["max"], nlohmann::json::parse(loud.out)["max"]);
}

}  // namespace
}  // namespace lpv
