#include "tests/support/input_error_of.h"
#include "lpv/schedule/scheduled_controller.h"

#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "lpv/core/error.h"

namespace lpv {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// 2-D table: grid 3 x 2, n = 2 states, m = 2 inputs, p = 1 reference, with
// random (deterministic) gains, trims and feedforward at every node.
std::shared_ptr<const GainTable> MakeTable2D() {
  RectilinearGrid grid({{"speed", "m/s", {1.0, 2.5, 6.0}}, {"load", "kg", {0.0, 3.0}}});
  std::mt19937 engine(3);
  std::uniform_real_distribution<double> dist(-2.0, 2.0);
  auto random = [&] { return dist(engine); };
  std::vector<GainNode> nodes;
  for (std::size_t k = 0; k < grid.size(); ++k) {
    nodes.push_back({Eigen::MatrixXd::NullaryExpr(2, 2, random),
                     Eigen::MatrixXd::NullaryExpr(2, 1, random),
                     Eigen::VectorXd::NullaryExpr(2, random),
                     Eigen::VectorXd::NullaryExpr(2, random)});
  }
  return std::make_shared<const GainTable>(
      "arm", 1, grid, SignalList::Anonymous(2, "x"), SignalList::Anonymous(2, "u"),
      SignalList::Anonymous(1, "r"), nodes);
}

Eigen::VectorXd NodeLaw(const GainNode& node, const Eigen::VectorXd& x, const Eigen::VectorXd& r) {
  return node.u_trim - node.K * (x - node.x_trim) + node.Kr * r;
}

TEST(ScheduledControllerTest, AtNodesEqualsTheNodeLaw) {
  const auto table = MakeTable2D();
  ScheduledController controller(table);
  const Eigen::VectorXd x = (Eigen::VectorXd(2) << 0.7, -1.3).finished();
  const Eigen::VectorXd r = (Eigen::VectorXd(1) << 0.4).finished();
  for (std::size_t flat = 0; flat < table->grid().size(); ++flat) {
    const Eigen::VectorXd rho = table->grid().Point(flat);
    double u[2];
    EXPECT_EQ(controller.Step(rho.data(), x.data(), r.data(), u), kControllerOk);
    const Eigen::VectorXd expected = NodeLaw(table->node(flat), x, r);
    for (int i = 0; i < 2; ++i) {
      // 1e-13: same products, possibly summed in another order (|terms| < 10).
      EXPECT_NEAR(u[i], expected[i], 1e-13) << "node " << flat << " input " << i;
    }
    // The interpolated data at a node is the node's data, exactly.
    for (std::size_t k = 0; k < table->packed_stride(); ++k) {
      EXPECT_EQ(controller.last_gains()[k], table->packed_node(flat)[k]);
    }
  }
}

TEST(ScheduledControllerTest, TrimAndFeedforwardAreScheduled) {
  // 1-D, n = m = p = 1: K fixed, x_trim, u_trim and Kr vary across nodes.
  RectilinearGrid grid({{"rho", "1", {0.0, 1.0}}});
  std::vector<GainNode> nodes{
      {Eigen::MatrixXd::Constant(1, 1, 2.0), Eigen::MatrixXd::Constant(1, 1, 1.0),
       Eigen::VectorXd::Constant(1, 0.0), Eigen::VectorXd::Constant(1, -1.0)},
      {Eigen::MatrixXd::Constant(1, 1, 2.0), Eigen::MatrixXd::Constant(1, 1, 3.0),
       Eigen::VectorXd::Constant(1, 4.0), Eigen::VectorXd::Constant(1, 1.0)}};
  auto table = std::make_shared<const GainTable>("t", 1, grid, SignalList::Anonymous(1, "x"),
                                                 SignalList::Anonymous(1, "u"),
                                                 SignalList::Anonymous(1, "r"), nodes);
  ScheduledController controller(table);
  const double rho = 0.25;  // alpha = 0.25: x_trim = 1, u_trim = -0.5, Kr = 1.5 (exact)
  double u = 0.0;
  const double x_at_trim = 1.0, zero = 0.0, r = 2.0;
  controller.Step(&rho, &x_at_trim, &zero, &u);
  EXPECT_EQ(u, -0.5) << "at the scheduled trim state, u = u_trim(rho) (exact: dyadic values)";
  controller.Step(&rho, &x_at_trim, &r, &u);
  EXPECT_EQ(u, -0.5 + 1.5 * 2.0) << "feedforward Kr(rho) r with Kr(0.25) = 1.5";
  const double x = 3.0;
  controller.Step(&rho, &x, &zero, &u);
  EXPECT_EQ(u, -0.5 - 2.0 * (3.0 - 1.0));
  EXPECT_EQ(controller.last_gains()[2], 1.0);   // x_trim
  EXPECT_EQ(controller.last_gains()[3], -0.5);  // u_trim
}

// The lesson's node design (§4.1) and law u = -k1 x1 - k2 x2 + kr r.
std::array<double, 3> LessonGains(double rho) {
  const double a = 0.8 + 0.7 * rho, b = 1.4 - 0.5 * rho, g = 1.0 / (1.0 + 0.8 * rho);
  const double zeta = 0.85, wn = 2.2 - 0.4 * rho;
  return {(wn * wn - b) / g, (2.0 * zeta * wn - a) / g, wn * wn / g};
}

TEST(ScheduledControllerTest, ReproducesLessonControlLawBitForBit) {
  RectilinearGrid grid({{"rho", "1", {0.0, 0.5, 1.0}}});
  std::vector<GainNode> nodes;
  for (const double rho : {0.0, 0.5, 1.0}) {
    const auto k = LessonGains(rho);
    nodes.push_back({(Eigen::MatrixXd(1, 2) << k[0], k[1]).finished(),
                     Eigen::MatrixXd::Constant(1, 1, k[2]), Eigen::VectorXd::Zero(2),
                     Eigen::VectorXd::Zero(1)});
  }
  auto table = std::make_shared<const GainTable>("lesson", 1, grid, SignalList::Anonymous(2, "x"),
                                                 SignalList::Anonymous(1, "u"),
                                                 SignalList::Anonymous(1, "r"), nodes);
  ScheduledController controller(table);
  std::mt19937 engine(5);
  std::uniform_real_distribution<double> urho(0.0, 1.0), ux(-2.0, 2.0);
  for (int k = 0; k < 1000; ++k) {
    const double rho = urho(engine);
    const double x[2] = {ux(engine), ux(engine)};
    const double r = ux(engine);
    // The lesson: interpolate (lerp on the enclosing cell), then the law.
    const std::size_t i = rho <= 0.5 ? 0 : 1;
    const double alpha = (rho - 0.5 * static_cast<double>(i)) / 0.5;
    const auto left = LessonGains(0.5 * static_cast<double>(i));
    const auto right = LessonGains(0.5 * static_cast<double>(i + 1));
    auto lerp = [alpha](double v0, double v1) { return (1.0 - alpha) * v0 + alpha * v1; };
    const double expected = -lerp(left[0], right[0]) * x[0] - lerp(left[1], right[1]) * x[1] +
                            lerp(left[2], right[2]) * r;
    double u;
    controller.Step(&rho, x, &r, &u);
    // Exact: identical operations (0 - (a + b) + c == -a - b + c in IEEE).
    EXPECT_EQ(u, expected) << "rho " << rho;
  }
}

TEST(ScheduledControllerTest, SaturatesToLimitsAndFlags) {
  const auto table = MakeTable2D();
  ActuatorLimits limits{(Eigen::VectorXd(2) << -1.0, -kInf).finished(),
                        (Eigen::VectorXd(2) << 1.0, 0.5).finished()};
  ScheduledController controller(table, limits);
  const Eigen::VectorXd rho = table->grid().Point(0);
  const double r = 0.0;
  std::mt19937 engine(6);
  std::uniform_real_distribution<double> ux(-50.0, 50.0);
  int saturated_steps = 0;
  for (int k = 0; k < 500; ++k) {
    const double x[2] = {ux(engine), ux(engine)};
    double u[2];
    const std::uint32_t flags = controller.Step(rho.data(), x, &r, u);
    const double* unsat = controller.last_unsaturated();
    bool hit = false;
    for (int i = 0; i < 2; ++i) {
      const double expected = std::max(limits.u_min[i], std::min(limits.u_max[i], unsat[i]));
      EXPECT_EQ(u[i], expected);
      hit = hit || unsat[i] != expected;
    }
    EXPECT_EQ((flags & kInputSaturated) != 0, hit);
    saturated_steps += hit ? 1 : 0;
  }
  EXPECT_GT(saturated_steps, 100) << "the sample must exercise saturation";
  EXPECT_LT(saturated_steps, 500) << "and also unsaturated steps";
}

TEST(ScheduledControllerTest, ClampsScheduleOutOfRangeAndFlags) {
  const auto table = MakeTable2D();
  ScheduledController controller(table);
  const double x[2] = {0.3, 0.2}, r = 1.0;
  double u_out[2], u_edge[2];
  const double outside[2] = {10.0, -4.0};  // above speed, below load
  const double edge[2] = {6.0, 0.0};       // grid point (2, 0), flat 4
  EXPECT_EQ(controller.Step(outside, x, &r, u_out), kScheduleClamped);
  EXPECT_EQ(controller.Step(edge, x, &r, u_edge), kControllerOk);
  EXPECT_EQ(u_out[0], u_edge[0]);
  EXPECT_EQ(u_out[1], u_edge[1]);
  const double nan_rho[2] = {kNaN, 1.0};
  EXPECT_EQ(controller.Step(nan_rho, x, &r, u_out) & kScheduleClamped, kScheduleClamped);
  EXPECT_TRUE(std::isfinite(u_out[0]) && std::isfinite(u_out[1]));
}

TEST(ScheduledControllerTest, NonFiniteInputHoldsOutput) {
  const auto table = MakeTable2D();
  ActuatorLimits limits{Eigen::VectorXd::Constant(2, -0.5), Eigen::VectorXd::Constant(2, 0.5)};
  ScheduledController controller(table, limits);
  const Eigen::VectorXd rho = table->grid().Point(3);
  const GainNode& node = table->node(3);
  const double bad_x[2] = {kNaN, 0.0};
  const double r = 0.1;
  double u[2];
  // Before any output: the scheduled trim input, clamped to the limits.
  const std::uint32_t first = controller.Step(rho.data(), bad_x, &r, u);
  EXPECT_EQ(first & kNonFiniteInput, kNonFiniteInput);
  const bool trim_outside = node.u_trim.cwiseAbs().maxCoeff() > 0.5;
  EXPECT_EQ((first & kInputSaturated) != 0, trim_outside) << "a held trim is still clamped";
  for (int i = 0; i < 2; ++i) EXPECT_EQ(u[i], std::max(-0.5, std::min(0.5, node.u_trim[i])));

  const double good_x[2] = {0.01, -0.02};
  double u_good[2];
  controller.Step(rho.data(), good_x, &r, u_good);
  const double inf_x[2] = {0.0, kInf};
  EXPECT_EQ(controller.Step(rho.data(), inf_x, &r, u) & kNonFiniteInput, kNonFiniteInput);
  EXPECT_EQ(u[0], u_good[0]);
  EXPECT_EQ(u[1], u_good[1]);
  const double nan_r = kNaN;
  EXPECT_EQ(controller.Step(rho.data(), good_x, &nan_r, u) & kNonFiniteInput, kNonFiniteInput);
  EXPECT_EQ(u[0], u_good[0]);
  // Recovery: valid input computes the law again.
  const double other_x[2] = {0.05, 0.03};
  EXPECT_EQ(controller.Step(rho.data(), other_x, &r, u) & kNonFiniteInput, 0u);
  const Eigen::VectorXd expected =
      NodeLaw(node, Eigen::Map<const Eigen::VectorXd>(other_x, 2), Eigen::VectorXd::Constant(1, r));
  // 1e-13: summation order may differ from Eigen's (|terms| < 10).
  EXPECT_NEAR(u[0], std::max(-0.5, std::min(0.5, expected[0])), 1e-13);
  EXPECT_NEAR(u[1], std::max(-0.5, std::min(0.5, expected[1])), 1e-13);
}

std::string ErrorOf(const std::function<void()>& f) { return testing_support::InputErrorOf(f); }

TEST(ScheduledControllerTest, RejectsBadLimitsAndNullTable) {
  const auto table = MakeTable2D();
  auto limits = [](Eigen::VectorXd lo, Eigen::VectorXd hi) { return ActuatorLimits{lo, hi}; };
  const Eigen::VectorXd two = Eigen::VectorXd::Constant(2, 1.0);
  EXPECT_THAT(ErrorOf([&] { ScheduledController(nullptr); }), HasSubstr("null gain table"));
  EXPECT_THAT(ErrorOf([&] { ScheduledController(table, limits(Eigen::VectorXd::Zero(3), two)); }),
              AllOf(HasSubstr("limits.u_min"), HasSubstr("got 3 entries")));
  EXPECT_THAT(ErrorOf([&] { ScheduledController(table, limits(-two, Eigen::VectorXd())); }),
              AllOf(HasSubstr("limits.u_max"), HasSubstr("got 0 entries")));
  EXPECT_THAT(ErrorOf([&] {
                ScheduledController(table, limits((Eigen::VectorXd(2) << -1.0, kNaN).finished(),
                                                  two));
              }),
              AllOf(HasSubstr("limits.u_min[1]"), HasSubstr("NaN")));
  EXPECT_THAT(ErrorOf([&] {
                ScheduledController(table, limits(-two, (Eigen::VectorXd(2) << 1.0, -2.0).finished()));
              }),
              AllOf(HasSubstr("limits[1]"), HasSubstr("u_min must be <= u_max"), HasSubstr("-1 > -2")));
  EXPECT_THAT(ErrorOf([&] { ScheduledController(table, limits(-two, -kInf * two)); }),
              HasSubstr("limits.u_max[0]"));
  EXPECT_EQ(ErrorOf([&] { ScheduledController(table, limits(two, two)); }), "<no error>")
      << "u_min == u_max is allowed";
}

}  // namespace
}  // namespace lpv
