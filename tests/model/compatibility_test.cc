// Tests of the coordinate-compatibility checks between models, parameter
// sets and grids (§2): each mismatch is rejected naming the first position
// and both values.
#include "tests/support/input_error_of.h"
#include "lpv/model/compatibility.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "lpv/core/error.h"

namespace lpv {
namespace {

using ::testing::HasSubstr;

std::string ErrorOf(const std::function<void()>& f) { return testing_support::InputErrorOf(f); }

struct ModelSpec {
  std::vector<Parameter> parameters = {Parameter("speed", "m/s", 10, 30),
                                       Parameter("alt", "m", 0, 1000)};
  std::vector<Signal> states = {{"alpha", "rad"}, {"q", "rad/s"}};
  std::vector<Signal> inputs = {{"elevator", "rad"}};
};

LpvModel Build(const ModelSpec& spec) {
  LpvModelData data;
  data.parameters = ParameterSet(spec.parameters);
  data.a = ParameterMatrix::Constant(-Eigen::MatrixXd::Identity(2, 2));
  data.bu = ParameterMatrix::Constant(Eigen::MatrixXd::Ones(2, 1));
  data.states = SignalList(spec.states);
  data.inputs = SignalList(spec.inputs);
  return LpvModel(data);
}

TEST(CompatibilityTest, IdenticalCoordinatesAreAccepted) {
  EXPECT_NO_THROW(CheckModelsCompatible(Build({}), "a.json", Build({}), "b.json"));
  // Ranges may differ: only names, units and order are coordinates.
  ModelSpec wider;
  wider.parameters[0] = Parameter("speed", "m/s", 0, 50);
  EXPECT_NO_THROW(CheckModelsCompatible(Build({}), "a.json", Build(wider), "b.json"));
}

TEST(CompatibilityTest, ReorderedStatesAreRejected) {
  ModelSpec swapped;
  swapped.states = {{"q", "rad/s"}, {"alpha", "rad"}};
  EXPECT_THAT(
      ErrorOf([&] { CheckModelsCompatible(Build({}), "a.json", Build(swapped), "b.json"); }),
      HasSubstr("a.json vs b.json: states[0]: signals differ in name, order or unit "
                "(got 'alpha' [rad] vs 'q' [rad/s])"));
}

TEST(CompatibilityTest, RenamedInputIsRejected) {
  ModelSpec renamed;
  renamed.inputs = {{"stabilator", "rad"}};
  EXPECT_THAT(
      ErrorOf([&] { CheckModelsCompatible(Build({}), "a.json", Build(renamed), "b.json"); }),
      HasSubstr("inputs[0]: signals differ in name, order or unit (got 'elevator' [rad] vs "
                "'stabilator' [rad])"));
}

TEST(CompatibilityTest, UnitMismatchIsRejected) {
  ModelSpec degrees;
  degrees.states = {{"alpha", "deg"}, {"q", "rad/s"}};
  EXPECT_THAT(
      ErrorOf([&] { CheckModelsCompatible(Build({}), "a.json", Build(degrees), "b.json"); }),
      HasSubstr("states[0]: signals differ in name, order or unit (got 'alpha' [rad] vs "
                "'alpha' [deg])"));
  ModelSpec feet;
  feet.parameters[1] = Parameter("alt", "ft", 0, 1000);
  EXPECT_THAT(
      ErrorOf([&] { CheckModelsCompatible(Build({}), "a.json", Build(feet), "b.json"); }),
      HasSubstr(
          "parameters[1]: signals differ in name, order or unit (got 'alt' [m] vs 'alt' [ft])"));
}

TEST(CompatibilityTest, ParameterOrderSwappedIsRejected) {
  ModelSpec swapped;
  swapped.parameters = {Parameter("alt", "m", 0, 1000), Parameter("speed", "m/s", 10, 30)};
  EXPECT_THAT(
      ErrorOf([&] { CheckModelsCompatible(Build({}), "a.json", Build(swapped), "b.json"); }),
      HasSubstr("a.json vs b.json: parameters[0]: signals differ in name, order or unit "
                "(got 'speed' [m/s] vs 'alt' [m])"));
}

TEST(CompatibilityTest, DifferentSchedulingIsRejected) {
  LpvModelData polytope;
  polytope.a = ParameterMatrix::Polytopic(
      {-Eigen::MatrixXd::Identity(2, 2), -Eigen::MatrixXd::Identity(2, 2)});
  EXPECT_THAT(
      ErrorOf([&] { CheckModelsCompatible(Build({}), "a.json", LpvModel(polytope), "p.json"); }),
      HasSubstr("a.json vs p.json: scheduling: models are scheduled differently"));
  LpvModelData three = polytope;
  three.a = ParameterMatrix::Polytopic({-Eigen::MatrixXd::Identity(2, 2),
                                        -Eigen::MatrixXd::Identity(2, 2),
                                        -Eigen::MatrixXd::Identity(2, 2)});
  EXPECT_THAT(ErrorOf([&] {
                CheckModelsCompatible(LpvModel(polytope), "p.json", LpvModel(three), "q.json");
              }),
              HasSubstr("vertices: polytopes have different vertex counts (got 2 vs 3)"));
}

TEST(CompatibilityTest, GridOutsideParameterRangeIsRejected) {
  const ParameterSet parameters(
      {Parameter("speed", "m/s", 10, 30), Parameter("alt", "m", 0, 1000)});
  const RectilinearGrid inside({{"speed", "m/s", {10, 20, 30}}, {"alt", "m", {0, 1000}}});
  EXPECT_NO_THROW(CheckGridWithinParameters(inside, "table", parameters, "model"));
  const RectilinearGrid outside({{"speed", "m/s", {10, 20, 35}}, {"alt", "m", {0, 1000}}});
  EXPECT_THAT(
      ErrorOf([&] { CheckGridWithinParameters(outside, "table", parameters, "model"); }),
      HasSubstr("table vs model: grid.axes[0].points[2]: grid point outside the range [10, 30] "
                "of parameter 'speed' (got 35)"));
  const RectilinearGrid renamed({{"speed", "m/s", {10, 30}}, {"height", "m", {0, 1000}}});
  EXPECT_THAT(
      ErrorOf([&] { CheckGridWithinParameters(renamed, "table", parameters, "model"); }),
      HasSubstr(
          "grid axes[1]: signals differ in name, order or unit (got 'height' [m] vs 'alt' [m])"));
}

}  // namespace
}  // namespace lpv
