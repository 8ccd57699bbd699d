// `lpv trim` end to end: a plant file of a cart with a tabulated friction,
// trimmed over its mass grid (the closed form: force = k pos), its --json
// keys, a node outside the force limit reported without a trim, and bad
// input naming the field (exit 2).
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/support/cli_runner.h"

namespace lpv {
namespace {

using testing_support::RunLpv;
using testing_support::ScratchPath;
using testing_support::WriteTextFile;

// mass x'' = force - k(mass) pos - friction(vel, mass), k = 2 mass (a table
// would do; here an expression), |force| <= 7: held at pos = 0.5 the force
// is k pos = mass, within the limit for mass 1, 3, 5 and not for 8.
const char* kCart = R"json({
  "format": "lpv-plant/1",
  "name": "cart",
  "parameters": [{"name": "mass", "unit": "kg", "min": 1, "max": 8, "nominal": 3, "rate": 0.2, "grid": [1, 3, 5, 8]}],
  "states": [{"name": "pos", "unit": "m"}, {"name": "vel", "unit": "m/s"}],
  "inputs": [{"name": "force", "unit": "N", "min": -7, "max": 7}],
  "tables": {"friction": {"breakpoints": [[-2, 0, 2], [1, 8]], "values": [[-1, -2], [0, 0], [1, 2]],
                          "extrapolation": "clamp"}},
  "f": ["vel", "(force - 2 * mass * pos - friction(vel, mass)) / mass"],
  "trim": {"conditions": ["pos = 0.5"], "initial": {"force": 1}}
})json";

TEST(TrimCliTest, TrimsEveryNodeWithinTheLimitsAndReportsTheOthers) {
  const std::string path = ScratchPath("cart.json");
  WriteTextFile(path, kCart);
  const auto r = RunLpv("trim '" + path + "' --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["converged"], 3);
  ASSERT_EQ(j["nodes"].size(), 4u);
  for (int i = 0; i < 3; ++i) {
    const double mass = j["nodes"][i]["rho"][0];
    EXPECT_TRUE(j["nodes"][i]["converged"].get<bool>());
    EXPECT_NEAR(j["nodes"][i]["u"][0].get<double>(), mass, 1e-8);  // force = 2 mass * 0.5
    EXPECT_NEAR(j["nodes"][i]["x"][0].get<double>(), 0.5, 1e-9);
  }
  EXPECT_FALSE(j["nodes"][3]["converged"].get<bool>());  // mass 8 needs 8 N > 7 N
  EXPECT_TRUE(j["nodes"][3]["u"][0].is_null());
  EXPECT_TRUE(j["nodes"][1]["started_from"].is_null());  // the nominal node (mass 3)
  const auto human = RunLpv("trim '" + path + "'");
  EXPECT_NE(human.out.find("3 of 4 nodes trimmed"), std::string::npos) << human.out;
  // --out needs a trim at every node: exit 3 and no file.
  const std::string model = ScratchPath("cart_model.json");
  std::remove(model.c_str());
  const auto out = RunLpv("trim '" + path + "' --out '" + model + "'");
  EXPECT_EQ(out.status, 3) << out.err;
  EXPECT_NE(out.err.find("not written: 1 of 4 nodes have no trim"), std::string::npos) << out.err;
  EXPECT_FALSE(std::ifstream(model).good());
}

TEST(TrimCliTest, OutWritesAModelThatLoadsAndCertifies) {
  std::string text = kCart;
  text.replace(text.find(", 8]}]"), 6, "]}]");  // grid 1, 3, 5: every node trims
  text.replace(text.find("\"max\": 8"), 8, "\"max\": 5");
  const std::string path = ScratchPath("cart5.json"), model = ScratchPath("cart5_model.json");
  WriteTextFile(path, text);
  const auto r = RunLpv("trim '" + path + "' --out '" + model + "' --json");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["out"], model);
  const auto v = RunLpv("validate '" + model + "' --json");
  ASSERT_EQ(v.status, 0) << v.err;
  const nlohmann::json j = nlohmann::json::parse(v.out);
  EXPECT_EQ(j["form"]["A"], "gridded");
  // mass x'' = force - 2 mass pos - friction: A21 = -2 at every node.
  const auto c = RunLpv("certify '" + model + "' --lyapunov affine --json");
  EXPECT_EQ(c.status, 0) << c.err;
}

TEST(TrimCliTest, BadInputNamesTheFieldAndExitsTwo) {
  const std::string path = ScratchPath("cart_bad.json");
  std::string text = kCart;
  text.replace(text.find("pos = 0.5"), 9, "pos < 0.5");
  WriteTextFile(path, text);
  const auto r = RunLpv("trim '" + path + "'");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("trim.conditions[0]: use <= or >="), std::string::npos) << r.err;
  const auto missing = RunLpv("trim");
  EXPECT_EQ(missing.status, 2);
  const auto problem = RunLpv("trim '" + std::string(LPV_SOURCE_DIR) + "/problems/gridded_pitch_axis.json'");
  EXPECT_EQ(problem.status, 2);
  EXPECT_NE(problem.err.find("lpv-plant/1"), std::string::npos) << problem.err;
}

}  // namespace
}  // namespace lpv
