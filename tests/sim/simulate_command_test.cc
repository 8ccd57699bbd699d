// End-to-end tests of `lpv simulate lesson` (docs/cli.md, docs/formats.md;
// the figures: docs/guide.md, "The lesson's example"): runs the built
// program and checks its output.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/cli_runner.h"

namespace {

using lpv::testing_support::CliResult;
using lpv::testing_support::ReadTextFile;
using RunResult = CliResult;

std::string TempPath(const std::string& name) { return lpv::testing_support::ScratchPath(name); }
// Runs `lpv simulate <args>`.
RunResult RunCli(const std::string& args) { return lpv::testing_support::RunLpv("simulate " + args); }

// The lesson's printed values (§10/§11 output, 6 decimals); 1e-6 covers the
// print rounding (<= 5e-7).
constexpr double kPrintedRms = 0.069618;
constexpr double kPrintedPeakError = 0.136925;
constexpr double kPrintedPeakControl = 1.506193;

TEST(SimulateCommandTest, JsonHasTheLessonsMetricsAndNodes) {
  const RunResult run = RunCli("lesson --json");
  ASSERT_EQ(run.status, 0) << run.err;
  const nlohmann::json json = nlohmann::json::parse(run.out);  // exactly one JSON object
  ASSERT_TRUE(json.is_object());
  for (const char* key : {"rms_error", "peak_error", "peak_control", "saturation_time", "nodes",
                          "integrator", "dt", "duration", "samples", "final_time", "status",
                          "schedule_clamped_time", "rate_limited_time", "envelope_clamped_time",
                          "holding_time"}) {
    EXPECT_TRUE(json.contains(key)) << key;
  }
  EXPECT_EQ(json["status"], "completed");
  EXPECT_FALSE(json.contains("failure_time"));
  EXPECT_EQ(json["final_time"].get<double>(), 40.0);  // 20000 * 0.002 rounds to 40 exactly
  EXPECT_TRUE(run.err.empty()) << run.err;            // no warning: 40 is a multiple of 0.002
  // The default nodes span the whole envelope: the schedule is never clamped
  // to the table. The conditioned schedule moves at most 0.117 /s (measured
  // on the CSV trace), far below the rate limit 0.9 /s, so the rate limit
  // is never active in the lesson's run (0.000 s); the raw schedule stays in
  // [0.022, 0.962], so neither envelope clamp nor hold happen.
  EXPECT_EQ(json["schedule_clamped_time"].get<double>(), 0.0);
  EXPECT_EQ(json["rate_limited_time"].get<double>(), 0.0);
  EXPECT_EQ(json["envelope_clamped_time"].get<double>(), 0.0);
  EXPECT_EQ(json["holding_time"].get<double>(), 0.0);
  EXPECT_NEAR(json["rms_error"].get<double>(), kPrintedRms, 1e-6);
  EXPECT_NEAR(json["peak_error"].get<double>(), kPrintedPeakError, 1e-6);
  EXPECT_NEAR(json["peak_control"].get<double>(), kPrintedPeakControl, 1e-6);
  EXPECT_EQ(json["saturation_time"].get<double>(), 0.0);  // |u| <= 1.51 < 8
  EXPECT_EQ(json["integrator"], "rk4");
  EXPECT_EQ(json["dt"].get<double>(), 0.002);
  EXPECT_EQ(json["duration"].get<double>(), 40.0);
  EXPECT_EQ(json["samples"].get<int>(), 20001);
  const nlohmann::json& nodes = json["nodes"];
  ASSERT_EQ(nodes.size(), 3u);
  // Closed-form gains (§4.1); printed with full precision: 1e-12.
  const double expected[3][4] = {
      {0.0, 3.44, 2.94, 4.84}, {0.5, 3.99, 3.15, 5.60}, {1.0, 4.212, 2.808, 5.832}};
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(nodes[i]["rho"].get<double>(), expected[i][0]);
    EXPECT_NEAR(nodes[i]["k1"].get<double>(), expected[i][1], 1e-12);
    EXPECT_NEAR(nodes[i]["k2"].get<double>(), expected[i][2], 1e-12);
    EXPECT_NEAR(nodes[i]["kr"].get<double>(), expected[i][3], 1e-12);
  }
}

TEST(SimulateCommandTest, HumanOutputIsTheLessons) {
  const RunResult run = RunCli("lesson");
  ASSERT_EQ(run.status, 0) << run.err;
  for (const char* line : {"node rho=0.000000: k1=3.440000, k2=2.940000, kr=4.840000",
                           "node rho=0.500000: k1=3.990000, k2=3.150000, kr=5.600000",
                           "node rho=1.000000: k1=4.212000, k2=2.808000, kr=5.832000",
                           "RMS tracking error: 0.069618", "Peak absolute error: 0.136925",
                           "Peak absolute control: 1.506193", "Saturation time: 0.000000",
                           "Status: completed", "final time 40.0 s",
                           "Schedule clamped to the table grid: 0.000000 s",
                           "Schedule rate limited: 0.000000 s",
                           "Schedule clamped to the envelope: 0.000000 s",
                           "Schedule holding last valid value: 0.000000 s"}) {
    EXPECT_NE(run.out.find(line), std::string::npos) << line << "\n" << run.out;
  }
}

TEST(SimulateCommandTest, CsvHasTheLessonsColumnsAndOneRowPerSample) {
  const std::string path = TempPath("trace.csv");
  const RunResult run = RunCli("lesson --nodes 0,0.25,1 --dt 0.01 --duration 25 --csv " + path);
  ASSERT_EQ(run.status, 0) << run.err;
  std::ifstream in(path);
  ASSERT_TRUE(in.good());
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header,
            "time,reference,position,rate,tracking_error,control,rho_raw,rho_filtered,k1,k2,kr");
  std::vector<std::string> rows;
  for (std::string line; std::getline(in, line);) rows.push_back(line);
  ASSERT_EQ(rows.size(), 2501u);  // N = 25 / 0.01 = 2500 intervals, k = 0..N
  EXPECT_EQ(rows.front().rfind("0,0,0,0,0,", 0), 0u) << rows.front();
  EXPECT_EQ(rows.back().rfind("25,", 0), 0u) << rows.back();
  for (const std::string& row : rows) {
    ASSERT_EQ(std::count(row.begin(), row.end(), ','), 10) << row;
  }
  std::remove(path.c_str());
}

TEST(SimulateCommandTest, CvodeAgreesWithTheLesson) {
  const RunResult run = RunCli("lesson --integrator cvode --rtol 1e-8 --json");
  ASSERT_EQ(run.status, 0) << run.err;
  const nlohmann::json json = nlohmann::json::parse(run.out);
  EXPECT_EQ(json["integrator"], "cvode");
  EXPECT_EQ(json["rtol"].get<double>(), 1e-8);
  // CVODE at rtol 1e-8 vs the lesson's RK4 (itself ~1e-12 accurate): the
  // metrics move by ~1e-7 (measured); 1e-4 is the contract's bound.
  EXPECT_NEAR(json["rms_error"].get<double>(), kPrintedRms, 1e-4);
  EXPECT_NEAR(json["peak_error"].get<double>(), kPrintedPeakError, 1e-4);
  EXPECT_NEAR(json["peak_control"].get<double>(), kPrintedPeakControl, 1e-4);
}

TEST(SimulateCommandTest, BadInputsExitTwoNamingTheOption) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"lesson --dt 0", "--dt"},
      {"lesson --dt -0.1", "--dt"},
      {"lesson --dt abc", "--dt"},
      {"lesson --duration 0", "--duration"},
      {"lesson --duration nan", "--duration"},
      {"lesson --dt 2 --duration 1", "--dt"},
      {"lesson --integrator euler", "--integrator"},
      {"lesson --frobnicate", "--frobnicate"},
      {"lesson --nodes 0,0.5,0.5", "--nodes"},
      {"lesson --nodes 0.5", "--nodes"},
      {"lesson --nodes 0,x,1", "--nodes"},
      {"lesson --nodes 0,,1", "--nodes"},
      {"lesson --nodes 0,2", "--nodes"},
      {"lesson --dt", "--dt"},
      {"lesson --integrator cvode --rtol 0", "--rtol"},
      {"lesson --integrator cvode --atol -1", "--atol"},
      {"lesson --rtol 1e-6", "--rtol"},
      // A repeated option would silently override the first.
      {"lesson --dt 0.002 --dt 0.004", "--dt"},
      {"lesson --nodes=0,1 --nodes 0,0.5,1", "--nodes"},
      {"lesson --json --json", "--json"},
      {"lesson --integrator cvode --rtol 1e-6 --rtol=1e-7", "--rtol"},
      {"nosuchproblem", "nosuchproblem"},
  };
  for (const auto& [args, option] : cases) {
    const RunResult run = RunCli(args);
    EXPECT_EQ(run.status, 2) << args << "\n" << run.err;
    EXPECT_NE(run.err.find(option), std::string::npos) << args << "\n" << run.err;
    EXPECT_TRUE(run.out.empty()) << args << "\n" << run.out;
  }
  // And the value itself appears where there is one.
  EXPECT_NE(RunCli("lesson --dt abc").err.find("abc"), std::string::npos);
  EXPECT_NE(RunCli("lesson --integrator euler").err.find("euler"), std::string::npos);
}

TEST(SimulateCommandTest, DurationNotAMultipleOfDtReportsTheFinalTimeAndWarns) {
  // N = llround(40 / 0.003) = 13333 intervals (the lesson's rule): the last
  // sample is at 13333 * 0.003 = 39.999 s, not 40.
  const RunResult run = RunCli("lesson --dt 0.003 --json");
  ASSERT_EQ(run.status, 0) << run.err;
  const nlohmann::json json = nlohmann::json::parse(run.out);
  EXPECT_EQ(json["duration"].get<double>(), 40.0);
  EXPECT_NEAR(json["final_time"].get<double>(), 39.999, 1e-12);  // one product's rounding
  EXPECT_EQ(json["samples"].get<int>(), 13334);
  EXPECT_NE(run.err.find("warning"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("39.999"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("13333"), std::string::npos) << run.err;

  const RunResult human = RunCli("lesson --dt 0.003");
  ASSERT_EQ(human.status, 0) << human.err;
  EXPECT_NE(human.out.find("final time 39.999 s"), std::string::npos) << human.out;
  EXPECT_NE(human.err.find("warning"), std::string::npos) << human.err;
}

TEST(SimulateCommandTest, ScheduleClampAndConditionerTimesAreReported) {
  // Nodes 0.3, 0.35 cover a sliver of the schedule's range [0.03, 0.96]:
  // the controller clamps the schedule to the table most of the run
  // (measured 39.508 s of 40).
  const RunResult narrow = RunCli("lesson --nodes 0.3,0.35 --json");
  ASSERT_EQ(narrow.status, 0) << narrow.err;
  const nlohmann::json json = nlohmann::json::parse(narrow.out);
  EXPECT_GT(json["schedule_clamped_time"].get<double>(), 35.0);
  EXPECT_LE(json["schedule_clamped_time"].get<double>(), 40.0);
  const RunResult human = RunCli("lesson --nodes 0.3,0.35");
  EXPECT_NE(human.out.find("Schedule clamped to the table grid: 39."), std::string::npos)
      << human.out;

  // At dt = 0.55 s the conditioner's forward-Euler filter step (dt / tau =
  // 2.2 > 2) is unstable and its rate limit and envelope clamp take over
  // (measured 9.9 s and 8.8 s); the loop still completes.
  const RunResult coarse = RunCli("lesson --dt 0.55 --json");
  ASSERT_EQ(coarse.status, 0) << coarse.err;
  const nlohmann::json coarse_json = nlohmann::json::parse(coarse.out);
  EXPECT_EQ(coarse_json["status"], "completed");
  EXPECT_GT(coarse_json["rate_limited_time"].get<double>(), 1.0);
  EXPECT_GT(coarse_json["envelope_clamped_time"].get<double>(), 1.0);
}

TEST(SimulateCommandTest, IntegrationFailureIsAStatusNotAnInternalError) {
  // dt = 2 s: RK4 at 2 s steps of the loop diverges; the state overflows in
  // the interval starting at t = 14 s (sample 7).
  const RunResult run = RunCli("lesson --dt 2 --json");
  EXPECT_EQ(run.status, 0) << run.err;
  const nlohmann::json json = nlohmann::json::parse(run.out);
  EXPECT_EQ(json["status"], "integration_failed");
  EXPECT_EQ(json["failure_time"].get<double>(), 14.0);
  EXPECT_EQ(json["integration_status"], "non_finite_state");
  EXPECT_EQ(json["samples"].get<int>(), 8);  // samples 0..7 completed
  EXPECT_EQ(json["final_time"].get<double>(), 40.0);
  for (const char* key : {"rms_error", "peak_error", "peak_control", "saturation_time"}) {
    EXPECT_TRUE(json[key].is_number()) << key;
  }
  EXPECT_GT(json["peak_control"].get<double>(), 0.0);
  EXPECT_NE(run.err.find("integration failed"), std::string::npos) << run.err;

  const std::string path = TempPath("failed.csv");
  const RunResult human = RunCli("lesson --dt 2 --csv " + path);
  EXPECT_EQ(human.status, 0) << human.err;
  EXPECT_NE(human.out.find("Status: integration_failed in the interval starting at t = 14.0 s"),
            std::string::npos)
      << human.out;
  EXPECT_NE(human.out.find("RMS tracking error:"), std::string::npos) << human.out;
  // The samples completed are in the CSV (header + 8 rows).
  const std::string csv = ReadTextFile(path);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 9) << csv;
  std::remove(path.c_str());

  // CVODE (stable at dt = 2) fails for tolerances below the roundoff: the
  // solver's code and message are reported (measured: at the second
  // interval, t = 0.002 s).
  const RunResult cvode =
      RunCli("lesson --integrator cvode --rtol 1e-17 --atol 1e-30 --duration 1 --json");
  EXPECT_EQ(cvode.status, 0) << cvode.err;
  const nlohmann::json cvode_json = nlohmann::json::parse(cvode.out);
  EXPECT_EQ(cvode_json["status"], "integration_failed");
  EXPECT_EQ(cvode_json["integration_status"], "too_much_accuracy");
  EXPECT_TRUE(cvode_json["failure_time"].is_number());
  EXPECT_NE(cvode_json["solver_message"].get<std::string>().find("too much accuracy"),
            std::string::npos)
      << cvode_json["solver_message"];
}

TEST(SimulateCommandTest, CsvIntoAMissingDirectoryFailsBeforeSimulating) {
  const std::string path = TempPath("no_such_directory") + "/trace.csv";
  // 4000001 samples with CVODE take half a minute or more to simulate; the
  // bad path must be reported at once.
  const auto start = std::chrono::steady_clock::now();
  const RunResult run =
      RunCli("lesson --integrator cvode --dt 1e-4 --duration 400 --csv '" + path + "'");
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(run.status, 2) << run.err;
  EXPECT_NE(run.err.find(path), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("--csv"), std::string::npos) << run.err;
  EXPECT_TRUE(run.out.empty()) << run.out;
  EXPECT_LT(seconds, 5.0);
}

TEST(SimulateCommandTest, TooManySamplesIsAUsageError) {
  // 40 / 1e-8 + 1 = 4e9 + 1 trace rows would not fit in memory (bad_alloc,
  // exit 1, before the fix); with --csv at most 5e6 samples, without 5e7.
  const std::string path = TempPath("huge.csv");
  for (const std::string& args : {"lesson --dt 1e-8 --csv " + path, std::string("lesson --dt 1e-7"),
                                  std::string("lesson --dt 1e-5 --duration 1e4")}) {
    const RunResult run = RunCli(args);
    EXPECT_EQ(run.status, 2) << args << "\n" << run.err;
    EXPECT_NE(run.err.find("--dt"), std::string::npos) << args << "\n" << run.err;
    EXPECT_NE(run.err.find("--duration"), std::string::npos) << args << "\n" << run.err;
    EXPECT_NE(run.err.find("samples"), std::string::npos) << args << "\n" << run.err;
    EXPECT_TRUE(run.out.empty()) << args << "\n" << run.out;
  }
  EXPECT_NE(RunCli("lesson --dt 1e-8 --csv " + path).err.find("4000000001"), std::string::npos);
  std::ifstream created(path);
  EXPECT_FALSE(created.good());  // rejected before the file was opened
}

}  // namespace
