// Trim of lpv-plant/1 files (lpv/trim/trim.h) with Ipopt: a pendulum held
// at an angle by a limited torque, against the closed form; nodes past the
// torque limit reported as not trimmed; continuation recorded; inequality
// conditions and objectives; trim conditions refused when they
// over-determine the system.
#include "lpv/trim/trim.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "lpv/core/error.h"
#include "lpv/model/problem_file.h"
#include "lpv/trim/linearised_problem.h"

namespace lpv {
namespace {

// theta'' = (-m g L sin(theta) - c omega - drag(omega) omega + torque) / J,
// |torque| <= 2, L in {0.5, 1, 1.5}; held at theta = `angle`.
std::string Pendulum(const std::string& trim) {
  return R"json({
  "format": "lpv-plant/1",
  "name": "pendulum",
  "parameters": [{"name": "L", "unit": "m", "min": 0.5, "max": 1.5, "nominal": 1, "rate": 0.1, "grid": [0.5, 1, 1.5]}],
  "states": [{"name": "theta", "unit": "rad", "min": -3, "max": 3}, {"name": "omega", "unit": "rad/s"}],
  "inputs": [{"name": "torque", "unit": "N m", "min": -2, "max": 2}],
  "constants": {"g": 9.81, "m": 1.0, "c": 0.1},
  "tables": {"drag": {"breakpoints": [[-10, 0, 10]], "values": [5, 0, 5]}},
  "definitions": [{"name": "J", "value": "m * L^2"}],
  "f": ["omega", "(-m * g * L * sin(theta) - c * omega - drag(omega) * omega + torque) / J"],
  "outputs": [{"name": "height", "unit": "m", "value": "-L * cos(theta)"}],
  "trim": )json" + trim + "}";
}

TEST(TrimTest, HoldsThePendulumAtTheAngleWithTheClosedFormTorque) {
  const NonlinearPlant plant =
      ParsePlantFile(Pendulum(R"({"conditions": ["theta = 0.2"], "initial": {"torque": 0.5}})"), "p.json");
  std::unique_ptr<NlpSolver> ipopt = MakeIpoptNlpSolver();
  const TrimReport r = TrimPlant(plant, *ipopt);
  ASSERT_EQ(r.nodes.size(), 3u);
  // torque = m g L sin(0.2): 0.975 and 1.949 N m inside the limit, 2.924 at
  // L = 1.5 outside it (so no trim there).
  for (std::size_t i = 0; i < 2; ++i) {
    const TrimNode& t = r.nodes[i];
    const double L = t.rho(0);
    ASSERT_TRUE(t.converged) << t.status;
    // Tolerance: the NLP's constraint tolerance (1e-10) on f2 = .../J.
    EXPECT_NEAR(t.u(0), 9.81 * L * std::sin(0.2), 1e-8);
    EXPECT_NEAR(t.x(0), 0.2, 1e-9);
    EXPECT_NEAR(t.x(1), 0.0, 1e-9);
    EXPECT_NEAR(t.y(0), -L * std::cos(0.2), 1e-9);
    EXPECT_LE(t.residual, 1e-8);
  }
  EXPECT_FALSE(r.nodes[2].converged);
  EXPECT_NE(r.summary.find("2 of 3 nodes trimmed"), std::string::npos) << r.summary;
  // The nominal node (L = 1) starts from the initial guess, its neighbours from it.
  EXPECT_EQ(r.nodes[1].started_from, -1);
  EXPECT_EQ(r.nodes[0].started_from, 1);
  EXPECT_NE(r.branch.find("L = 1"), std::string::npos) << r.branch;
}

TEST(TrimTest, InequalitiesAndAnObjectiveChooseAmongTrims) {
  // With f = 0 alone (omega = 0), every theta with |m g L sin(theta)| <= 2 trims; the
  // objective (theta - 0.3)^2 and theta >= 0.1 pick theta = 0.3 where the
  // torque allows it (L = 0.5: 1.45 N m; L = 1.5 needs 4.35: the largest
  // theta with 9.81 * 1.5 sin(theta) = 2 instead).
  const NonlinearPlant plant = ParsePlantFile(
      Pendulum(R"({"conditions": ["theta >= 0.1"], "objective": "(theta - 0.3)^2"})"), "p.json");
  std::unique_ptr<NlpSolver> ipopt = MakeIpoptNlpSolver();
  const TrimReport r = TrimPlant(plant, *ipopt);
  ASSERT_TRUE(r.nodes[0].converged) << r.nodes[0].status;
  EXPECT_NEAR(r.nodes[0].x(0), 0.3, 1e-6);
  ASSERT_TRUE(r.nodes[2].converged) << r.nodes[2].status;
  EXPECT_NEAR(r.nodes[2].x(0), std::asin(2.0 / (9.81 * 1.5)), 1e-6);
  EXPECT_NEAR(r.nodes[2].u(0), 2.0, 1e-6);  // at the limit
}

TEST(TrimTest, TheLinearisationAtTheTrimsIsAGriddedProblemWithTheTrims) {
  const NonlinearPlant plant = ParsePlantFile(Pendulum(R"({"conditions": ["theta = 0.1"]})"), "p.json");
  std::unique_ptr<NlpSolver> ipopt = MakeIpoptNlpSolver();
  const TrimReport r = TrimPlant(plant, *ipopt);
  ASSERT_EQ(r.converged, 3u) << r.summary;
  const LpvProblem problem = ParseProblem(LinearisedProblemJson(plant, r).dump(), "linearised.json");
  ASSERT_EQ(problem.trim.x.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    const double L = r.nodes[i].rho(0), J = L * L;
    const Eigen::VectorXd rho = Eigen::VectorXd::Constant(1, L);
    // A = [[0, 1], [-g cos(0.1) / L, (-c - d(drag omega)/domega at 0) / J]]: drag(omega) omega has
    // derivative 0 at omega = 0 (the table's value there is 0).
    Eigen::MatrixXd a(2, 2);
    a << 0, 1, -9.81 * std::cos(0.1) / L, -0.1 / J;
    EXPECT_LT((problem.model.a().Evaluate(rho) - a).norm(), 1e-9) << "node " << i;
    EXPECT_NEAR(problem.model.bu().Evaluate(rho)(1, 0), 1.0 / J, 1e-12);
    EXPECT_NEAR(problem.model.c().Evaluate(rho)(0, 0), L * std::sin(0.1), 1e-9);
    EXPECT_NEAR(problem.trim.u[i](0), 9.81 * L * std::sin(0.1), 1e-8);
    EXPECT_NEAR(problem.trim.y[i](0), -L * std::cos(0.1), 1e-9);
  }
  EXPECT_EQ(problem.model.states()[0].name, "theta");
  EXPECT_EQ(problem.model.inputs()[0].unit, "N m");
  // A family with a node that has no trim is not written.
  const NonlinearPlant steep = ParsePlantFile(Pendulum(R"({"conditions": ["theta = 0.2"]})"), "p.json");
  const TrimReport partial = TrimPlant(steep, *ipopt);
  ASSERT_EQ(partial.converged, 2u);
  EXPECT_THROW(LinearisedProblemJson(steep, partial), InputError);
}

TEST(TrimTest, ConditionsThatOverDetermineTheTrimAreRefused) {
  try {
    ParsePlantFile(Pendulum(R"({"conditions": ["theta = 0.2", "torque = 1"]})"), "p.json");
    ADD_FAILURE() << "two equalities for one input accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("trim.conditions: over-determine the trim"), std::string::npos) << e.what();
  }
  try {
    ParsePlantFile(Pendulum(R"({"conditions": ["omega < 1"]})"), "p.json");
    ADD_FAILURE() << "a strict inequality accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("use <= or >="), std::string::npos) << e.what();
  }
  try {
    ParsePlantFile(Pendulum(R"({"conditions": ["omega"]})"), "p.json");
    ADD_FAILURE() << "a condition without a comparator accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("exactly one of =, <=, >="), std::string::npos) << e.what();
  }
  try {
    ParsePlantFile(Pendulum(R"({"initial": {"height": 1}})"), "p.json");
    ADD_FAILURE() << "an initial value of an output accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("trim.initial.height: is not a state or an input"), std::string::npos);
  }
}

}  // namespace
}  // namespace lpv
