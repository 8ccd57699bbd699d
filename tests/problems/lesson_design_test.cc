// Tests of the lesson's closed-form node design and its gain table.
#include "examples/lesson/lesson_design.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "lpv/core/error.h"
#include "examples/lesson/lesson_axis.h"

namespace lpv::lesson {
namespace {

TEST(LessonDesignTest, PlacesTheClosedLoopPoles) {
  // At any rho the closed loop s^2 + (a + g k2) s + (b + g k1) must equal
  // s^2 + 2 zeta wn s + wn^2 (§4.1), and kr g = wn^2 (unit DC gain).
  for (double rho : {0.0, 0.13, 0.5, 0.77, 1.0}) {
    const LessonNodeGains gains = DesignLessonNode(rho);
    const PlantCoefficients c = LessonPlantCoefficients(rho);
    const double wn = LessonNaturalFrequency(rho);
    // A handful of roundings on numbers of order 10: 1e-12.
    EXPECT_NEAR(c.a + c.g * gains.k2, 2.0 * 0.85 * wn, 1e-12) << rho;
    EXPECT_NEAR(c.b + c.g * gains.k1, wn * wn, 1e-12) << rho;
    EXPECT_NEAR(c.g * gains.kr, wn * wn, 1e-12) << rho;
  }
}

TEST(LessonDesignTest, ValidatesNodeLists) {
  EXPECT_NO_THROW(ValidateLessonNodes({0.0, 1.0}));
  EXPECT_NO_THROW(ValidateLessonNodes({0.2, 0.5, 0.8}));
  EXPECT_THROW(ValidateLessonNodes({}), InputError);
  EXPECT_THROW(ValidateLessonNodes({0.5}), InputError);
  EXPECT_THROW(ValidateLessonNodes({0.0, 0.5, 0.5}), InputError);
  EXPECT_THROW(ValidateLessonNodes({0.5, 0.2}), InputError);
  EXPECT_THROW(ValidateLessonNodes({-0.1, 0.5}), InputError);
  EXPECT_THROW(ValidateLessonNodes({0.0, 1.5}), InputError);
  EXPECT_THROW(ValidateLessonNodes({0.0, std::numeric_limits<double>::quiet_NaN()}), InputError);
  try {
    ValidateLessonNodes({0.0, 0.7, 0.3}, "--nodes");
    FAIL() << "no exception";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("--nodes"), std::string::npos) << message;
    EXPECT_NE(message.find("nodes[2]"), std::string::npos) << message;
    EXPECT_NE(message.find("0.3"), std::string::npos) << message;
  }
}

TEST(LessonDesignTest, GainTableHoldsTheDesign) {
  const std::vector<double> nodes = {0.0, 0.1, 0.35, 0.9, 1.0};
  const GainTable table = MakeLessonGainTable(nodes);
  ASSERT_EQ(table.grid().dims(), 1u);
  EXPECT_EQ(table.grid().axis(0).points, nodes);
  EXPECT_EQ(table.n_states(), 2u);
  EXPECT_EQ(table.n_inputs(), 1u);
  EXPECT_EQ(table.n_references(), 1u);
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const LessonNodeGains g = DesignLessonNode(nodes[i]);
    const GainNode& node = table.node(i);
    EXPECT_EQ(node.K(0, 0), g.k1);
    EXPECT_EQ(node.K(0, 1), g.k2);
    EXPECT_EQ(node.Kr(0, 0), g.kr);
    EXPECT_EQ(node.x_trim.norm(), 0.0);
    EXPECT_EQ(node.u_trim.norm(), 0.0);
  }
  EXPECT_THROW(MakeLessonGainTable({1.0, 0.0}), InputError);
}

TEST(LessonDesignTest, SignalsAreTheLessons) {
  // r(t) = 0.40 sin(0.30 t) + 0.20 [t >= 8]; the raw schedule is clamped to [0, 1].
  EXPECT_EQ(LessonReference(0.0), 0.0);
  EXPECT_NEAR(LessonReference(7.999), 0.40 * std::sin(0.30 * 7.999), 1e-15);
  EXPECT_NEAR(LessonReference(8.0), 0.40 * std::sin(2.4) + 0.20, 1e-15);
  EXPECT_EQ(LessonRawSchedule(0.0), 0.5);
  for (double t = 0.0; t < 60.0; t += 0.01) {
    const double rho = LessonRawSchedule(t);
    ASSERT_GE(rho, 0.0);
    ASSERT_LE(rho, 1.0);
  }
  LessonAxisPlant plant;
  const double x[2] = {0.5, -0.2}, u[1] = {1.0}, p[1] = {0.5};
  double xdot[2];
  plant.Derivative(0.0, x, u, p, xdot);
  EXPECT_EQ(xdot[0], -0.2);
  // -a x2 - b x1 - 0.08 x1^3 + g u at rho = 0.5: a = 1.15, b = 1.15, g = 1/1.4.
  EXPECT_NEAR(xdot[1], 1.15 * 0.2 - 1.15 * 0.5 - 0.08 * 0.125 + 1.0 / 1.4, 1e-15);
}

}  // namespace
}  // namespace lpv::lesson
