// End-to-end tests of `lpv simulate lesson` (FORMATS.md, "The lesson's
// example as a built-in"): runs the built program and checks its output.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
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
                          "integrator", "dt", "duration", "samples"}) {
    EXPECT_TRUE(json.contains(key)) << key;
  }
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
                           "Peak absolute control: 1.506193", "Saturation time: 0.000000"}) {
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

}  // namespace
