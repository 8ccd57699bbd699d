// Tests of `lpv falsify` (lpv/cli/falsify_command.cc): the docs/formats.md keys
// (found, growth_rate, trajectory), the CSV, and bad usage with status 2.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "tests/support/cli_runner.h"

namespace lpv {
namespace {

using testing_support::ProblemPath;
using testing_support::ReadTextFile;
using testing_support::RunLpv;
using testing_support::ScratchPath;

TEST(FalsifyCommandTest, ReportsTheDestabilisingScheduleAsJsonAndCsv) {
  const std::string csv = ScratchPath("my.csv");
  const auto r = RunLpv("falsify " + ProblemPath("catalog/markus_yamabe.json") + " --horizon 20 --json --csv " + csv);
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["found"].get<bool>());
  EXPECT_GE(j["growth_rate"].get<double>(), 0.5);
  EXPECT_LE(j["period"].get<double>(), 10.0);  // at most half the horizon
  const auto& trajectory = j["trajectory"];
  ASSERT_GE(trajectory.size(), 2u);
  EXPECT_EQ(trajectory[0].size(), 9u);  // t and the octagon's 8 weights
  EXPECT_EQ(trajectory[0][0].get<double>(), 0.0);
  EXPECT_NEAR(trajectory.back()[0].get<double>(), 20.0, 1e-9);
  EXPECT_EQ(j["coordinates"].size(), 8u);
  const std::string text = ReadTextFile(csv);
  EXPECT_EQ(text.substr(0, text.find('\n')), "t,alpha1,alpha2,alpha3,alpha4,alpha5,alpha6,alpha7,alpha8,norm_x,x0,x1");
  // A certified loop: nothing found, still status 0.
  const auto s = RunLpv("falsify " + ProblemPath("spring.json") + " --json");
  ASSERT_EQ(s.status, 0) << s.err;
  EXPECT_FALSE(nlohmann::json::parse(s.out)["found"].get<bool>());
  const auto human = RunLpv("falsify " + ProblemPath("spring.json") + " --rate 2 --waypoints 2 --starts 2 --seed 3");
  ASSERT_EQ(human.status, 0) << human.err;
  EXPECT_NE(human.out.find("no destabilising schedule found"), std::string::npos) << human.out;
  EXPECT_NE(human.out.find("Floquet multipliers"), std::string::npos);
}

TEST(FalsifyCommandTest, BadUsageExitsWithStatusTwo) {
  for (const std::string& args : {std::string("falsify"), "falsify " + ProblemPath("spring.json") + " --rate -1",
                                  "falsify " + ProblemPath("spring.json") + " --waypoints 9",
                                  "falsify " + ProblemPath("spring.json") + " --horizon 0",
                                  "falsify " + ProblemPath("spring.json") + " --bogus",
                                  "falsify " + ScratchPath("missing.json")}) {
    const auto r = RunLpv(args);
    EXPECT_EQ(r.status, 2) << args << ": " << r.err;
    EXPECT_FALSE(r.err.empty()) << args;
  }
}

}  // namespace
}  // namespace lpv
