// Tests of CheckTableMatchesModel: a gain table is usable with a model only
// in the same coordinates (§2) and inside the model's parameter ranges.
#include "tests/support/input_error_of.h"
#include "lpv/schedule/table_model_check.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <functional>
#include <string>
#include <vector>

#include "lpv/core/error.h"

namespace lpv {
namespace {

using ::testing::HasSubstr;

std::string ErrorOf(const std::function<void()>& f) { return testing_support::InputErrorOf(f); }

LpvModel Model() {
  LpvModelData data;
  data.parameters = ParameterSet({Parameter("rho", "1", 0.0, 1.0)});
  data.a = ParameterMatrix::Constant(-Eigen::MatrixXd::Identity(2, 2));
  data.bu = ParameterMatrix::Constant(Eigen::MatrixXd::Ones(2, 1));
  data.states = SignalList(std::vector<Signal>{{"x", "m"}, {"v", "m/s"}});
  data.inputs = SignalList(std::vector<Signal>{{"u", "N"}});
  return LpvModel(data, "model.json");
}

GainTable Table(std::vector<double> points, std::vector<Signal> states,
                std::vector<Signal> inputs = {{"u", "N"}}, std::string axis = "rho",
                std::string unit = "1") {
  const RectilinearGrid grid({{axis, unit, points}});
  std::vector<GainNode> nodes(grid.size());
  for (GainNode& node : nodes) {
    node.K = Eigen::MatrixXd::Ones(static_cast<Eigen::Index>(inputs.size()),
                                   static_cast<Eigen::Index>(states.size()));
    node.Kr = Eigen::MatrixXd::Ones(static_cast<Eigen::Index>(inputs.size()), 1);
    node.x_trim = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(states.size()));
    node.u_trim = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(inputs.size()));
  }
  return GainTable("pitch", 3, grid, SignalList(states), SignalList(inputs),
                   SignalList(std::vector<Signal>{{"r", "m"}}), nodes);
}

const std::vector<Signal> kStates = {{"x", "m"}, {"v", "m/s"}};

TEST(TableModelCheckTest, MatchingTableIsAccepted) {
  EXPECT_NO_THROW(CheckTableMatchesModel(Table({0.0, 0.5, 1.0}, kStates), Model(), "model.json"));
  EXPECT_EQ(GainTableSource(Table({0.0, 1.0}, kStates)), "gain table 'pitch' v3");
}

TEST(TableModelCheckTest, GridOutsideRangeIsRejected) {
  EXPECT_THAT(
      ErrorOf([] {
        CheckTableMatchesModel(Table({0.0, 0.5, 1.2}, kStates), Model(), "model.json");
      }),
      HasSubstr("gain table 'pitch' v3 vs model.json: grid.axes[0].points[2]: grid point outside "
                "the range [0, 1] of parameter 'rho' (got 1.2)"));
  EXPECT_THAT(
      ErrorOf([] {
        CheckTableMatchesModel(Table({-0.5, 1.0}, kStates), Model(), "model.json");
      }),
      HasSubstr("points[0]: grid point outside the range [0, 1] of parameter 'rho' (got -0.5)"));
}

TEST(TableModelCheckTest, ReorderedStatesAreRejected) {
  EXPECT_THAT(
      ErrorOf([] {
        CheckTableMatchesModel(Table({0.0, 1.0}, {{"v", "m/s"}, {"x", "m"}}), Model(),
                               "model.json");
      }),
      HasSubstr("states[0]: signals differ in name, order or unit (got 'v' [m/s] vs 'x' [m])"));
}

TEST(TableModelCheckTest, RenamedInputAndUnitMismatchAreRejected) {
  EXPECT_THAT(
      ErrorOf([] {
        CheckTableMatchesModel(Table({0.0, 1.0}, kStates, {{"f", "N"}}), Model(), "m");
      }),
      HasSubstr("inputs[0]: signals differ in name, order or unit (got 'f' [N] vs 'u' [N])"));
  EXPECT_THAT(
      ErrorOf([] {
        CheckTableMatchesModel(Table({0.0, 1.0}, kStates, {{"u", "kN"}}), Model(), "m");
      }),
      HasSubstr("inputs[0]: signals differ in name, order or unit (got 'u' [kN] vs 'u' [N])"));
  EXPECT_THAT(
      ErrorOf([] {
        CheckTableMatchesModel(Table({0.0, 1.0}, kStates, {{"u", "N"}}, "rho", "deg"), Model(),
                               "m");
      }),
      HasSubstr(
          "grid axes[0]: signals differ in name, order or unit (got 'rho' [deg] vs 'rho' [1])"));
}

TEST(TableModelCheckTest, PolytopicModelIsRejected) {
  LpvModelData data;
  data.a = ParameterMatrix::Polytopic(
      {-Eigen::MatrixXd::Identity(2, 2), -Eigen::MatrixXd::Identity(2, 2)});
  EXPECT_THAT(ErrorOf([&] {
                CheckTableMatchesModel(Table({0.0, 1.0}, kStates), LpvModel(data), "p.json");
              }),
              HasSubstr("gain table 'pitch' v3 vs p.json: scheduling:"));
}

}  // namespace
}  // namespace lpv
