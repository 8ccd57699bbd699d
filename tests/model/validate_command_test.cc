// Runs the built `lpv validate` on good and bad problem files and checks the
// exit status (docs/cli.md: 0 when the command ran, 2 for bad input or usage)
// and the output streams.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "tests/support/cli_runner.h"

#include <unistd.h>

namespace {

using ::testing::HasSubstr;

using RunResult = lpv::testing_support::CliResult;

std::string TempPath(const std::string& name) { return lpv::testing_support::ScratchPath(name); }
RunResult RunValidate(const std::string& arguments) {
  return lpv::testing_support::RunLpv("validate " + arguments);
}

std::string Quoted(const std::string& path) { return "'" + path + "'"; }

const std::string kSpring = std::string(LPV_SOURCE_DIR) + "/problems/spring.json";

TEST(ValidateCommandTest, GoodFilePrintsSummary) {
  const RunResult r = RunValidate(Quoted(kSpring));
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("spring with scheduled stiffness"));
  EXPECT_THAT(r.out,
              HasSubstr("rho: range [0, 1], nominal 0, rate |rate| <= 0.5, grid [0, 0.5, 1]"));
  EXPECT_THAT(r.out, HasSubstr("A: 2x2 polynomial"));
  EXPECT_EQ(r.err, "");
}

TEST(ValidateCommandTest, JsonOutputHasRequiredKeys) {
  const RunResult r = RunValidate(Quoted(kSpring) + " --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("name"), "spring with scheduled stiffness");
  EXPECT_EQ(j.at("states").size(), 2u);
  EXPECT_EQ(j.at("parameters").at(0).at("name"), "rho");
  EXPECT_EQ(j.at("parameters").at(0).at("rate"), 0.5);
  EXPECT_EQ(j.at("form").at("A"), "polynomial");
  EXPECT_EQ(j.at("form").at("D"), "constant");
  EXPECT_EQ(j.at("matrices").at("B").at("rows"), 2);
}

TEST(ValidateCommandTest, ExampleFilesValidate) {
  for (const char* name : {"polytope_two_vertex.json", "gridded_pitch_axis.json"}) {
    const RunResult r =
        RunValidate(Quoted(std::string(LPV_SOURCE_DIR) + "/problems/" + name) + " --json");
    EXPECT_EQ(r.status, 0) << name << ": " << r.err;
  }
}

TEST(ValidateCommandTest, BadFileExitsTwoNamingTheField) {
  const std::string path = TempPath("bad.json");
  {
    std::ofstream out(path);
    out << R"({"format": "lpv-problem/1",
      "parameters": [{"name": "rho", "min": 0, "max": 1, "grid": [0, 0.5, 1.5]}],
      "A": [[-1]]})";
  }
  const RunResult r = RunValidate(Quoted(path));
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(
      r.err,
      HasSubstr(path + ": parameters[0].grid[2]: grid point outside the range [0, 1] (got 1.5)"));
  EXPECT_EQ(r.out, "");
}

TEST(ValidateCommandTest, OverflowingNumbersAndDuplicateKeysNameTheFieldInEveryFormat) {
  // validate reads the format tag before it picks a loader: that first
  // reading names the field too (it said only "invalid JSON: number
  // overflow parsing '1e999'"), whatever the format.
  struct Case {
    const char* text;
    const char* expected;
  };
  const Case cases[] = {
      {R"({"format": "lpv-problem/1", "A": [[-1, 1e999]]})",
       ": A[0][1]: number is out of the range of a double (not finite) (got 1e999)"},
      {R"({"format": "lpv-campaign/1", "name": "m", "duration": -1e999, "transitions": [{}]})",
       ": duration: number is out of the range of a double (not finite) (got -1e999)"},
      {R"({"format": "lpv-gain-table/1", "name": "t", "name": "u"})",
       ": name: duplicate key in a JSON object (got \"name\")"},
      {R"({"format": "lpv-nonlinear/1", "constants": {"c": 1, "c": 2}})",
       ": constants.c: duplicate key in a JSON object (got \"c\")"},
  };
  const std::string path = TempPath("overflow.json");
  for (const Case& c : cases) {
    {
      std::ofstream out(path);
      out << c.text;
    }
    const RunResult r = RunValidate(Quoted(path));
    EXPECT_EQ(r.status, 2) << c.text;
    EXPECT_THAT(r.err, HasSubstr(path + c.expected));
  }
}

TEST(ValidateCommandTest, CampaignNumbersHaveTheMagnitudeLimitOfEveryLoader) {
  const std::string path = TempPath("campaign_1e300.json");
  {
    std::ofstream out(path);
    out << R"({"format": "lpv-campaign/1", "name": "m", "duration": 1e300, "transitions": [{}]})";
  }
  const RunResult r = RunValidate(Quoted(path));
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.err, HasSubstr(path + ": duration: magnitude above 1e+100 (change the units) (got 1e+300)"));
}

TEST(ValidateCommandTest, DirectoryExitsTwoSayingItIsNotARegularFile) {
  const std::string dir = std::string(LPV_SOURCE_DIR) + "/problems";
  const RunResult r = RunValidate(Quoted(dir));
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.err, HasSubstr(dir + ": cannot read the problem file: the path is not a regular "
                                     "file (it is a directory)"));
  EXPECT_THAT(r.err, ::testing::Not(HasSubstr("unexpected end of input")));
  EXPECT_EQ(r.out, "");
}

TEST(ValidateCommandTest, UsageErrorsExitTwo) {
  EXPECT_EQ(RunValidate("").status, 2);
  const RunResult unknown = RunValidate(Quoted(kSpring) + " --frobnicate");
  EXPECT_EQ(unknown.status, 2);
  EXPECT_THAT(unknown.err, HasSubstr("--frobnicate"));
  const RunResult missing = RunValidate(Quoted(TempPath("does_not_exist.json")));
  EXPECT_EQ(missing.status, 2);
  EXPECT_THAT(missing.err, HasSubstr("cannot open"));
}

// Every lpv document is recognised by its "format" key before any other key
// is looked at (issue 24 item 9: validate on a gain table said "grid:
// unknown key"): validate checks gain tables and campaigns too, and every
// loader given a file of another lpv format names what the file is.
TEST(ValidateCommandTest, TablesAndCampaignsValidateAndForeignFormatsAreNamed) {
  const std::string problems = std::string(LPV_SOURCE_DIR) + "/problems/";
  const RunResult table = RunValidate(Quoted(problems + "gridded_pitch_axis_table.json"));
  ASSERT_EQ(table.status, 0) << table.err;
  EXPECT_THAT(table.out, HasSubstr("valid lpv-gain-table/1 'pitch damper' version 1: 6 nodes, K 1 x 2"));
  EXPECT_THAT(table.out, HasSubstr("axis airspeed [m/s]: 3 points from 40 to 80"));
  const RunResult tj = RunValidate(Quoted(problems + "gridded_pitch_axis_table.json") + " --json");
  ASSERT_EQ(tj.status, 0) << tj.err;
  const nlohmann::json t = nlohmann::json::parse(tj.out);
  EXPECT_EQ(t.at("nodes"), 6);
  EXPECT_EQ(t.at("grid").size(), 2u);
  const RunResult campaign = RunValidate(Quoted(problems + "gridded_pitch_axis_campaign.json") + " --json");
  ASSERT_EQ(campaign.status, 0) << campaign.err;
  const nlohmann::json c = nlohmann::json::parse(campaign.out);
  EXPECT_EQ(c.at("format"), "lpv-campaign/1");
  EXPECT_EQ(c.at("scenario"), "model");
  EXPECT_EQ(c.at("runs").get<int>(),
            c.at("transitions").get<int>() + c.at("monte_carlo").get<int>() + c.at("faults").get<int>());

  // A file of one lpv format where another is needed: named for what it
  // is, by each loader.
  const std::string model = Quoted(problems + "gridded_pitch_axis.json");
  const std::string table_path = Quoted(problems + "gridded_pitch_axis_table.json");
  struct Case {
    std::string command;
    std::string expected;
  };
  const Case cases[] = {
      {"certify " + table_path, "this file is a gain table (\"lpv-gain-table/1\"), not \"lpv-problem/1\""},
      {"certify " + model + " --table " + model, "this file is an LPV model (\"lpv-problem/1\"), not \"lpv-gain-table/1\""},
      {"campaign " + model, "not \"lpv-campaign/1\""},
      {"falsify " + table_path, "this file is a gain table"},
  };
  for (const Case& k : cases) {
    const RunResult r = lpv::testing_support::RunLpv(k.command);
    EXPECT_EQ(r.status, 2) << k.command;
    EXPECT_THAT(r.err, HasSubstr("format: " ));
    EXPECT_THAT(r.err, HasSubstr(k.expected)) << k.command;
    EXPECT_THAT(r.err, ::testing::Not(HasSubstr("unknown key"))) << k.command;
  }
  // An evidence document given to validate, and a wrong tag.
  const std::string foreign = TempPath("foreign.json");
  std::ofstream(foreign) << R"({"format": "lpv-evidence/1", "files": []})";
  EXPECT_THAT(RunValidate(Quoted(foreign)).err, HasSubstr("this file is an evidence document"));
  std::ofstream(foreign) << R"({"grid": [], "format": "lpv-gain-table/9"})";
  EXPECT_THAT(RunValidate(Quoted(foreign)).err, HasSubstr("format: unsupported format"));
}

}  // namespace
