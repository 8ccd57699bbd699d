// Tests of lpv/falsify/nonlinear_problem_file.h (lpv-nonlinear/1) and of
// `lpv falsify FILE` on such a file:
//  - problems/nonlinear/pumped_duffing.json is the linear
//    problems/pumped_oscillator.json plus a cubic spring: its symbolic
//    linearisation equals the linear model's A(k) and dA/dk to roundoff
//    (1e-14: the same affine entries evaluated), and its interval bounds
//    cover sampled norms;
//  - falsified at |k'| <= 20 (parametric resonance): from 1e-9 the nonlinear
//    loop grows like the linear one (the linear falsifier's simulated
//    growth, to 1e-6: the cubic term is 1e-18 of the linear one there), the
//    hardening spring slows the growth at larger amplitudes;
//  - a plant with inputs (duffing_plant.json) parses, linearises at u = 0
//    and is refused by the falsifier;
//  - bad files are rejected with the field named.
#include "lpv/falsify/nonlinear_problem_file.h"

#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <nlohmann/json.hpp>

#include "lpv/core/error.h"
#include "lpv/falsify/falsifier.h"
#include "lpv/model/problem_file.h"
#include "tests/support/cli_runner.h"

namespace lpv {
namespace {

const std::string kDuffing = "nonlinear/pumped_duffing.json";

TEST(NonlinearProblemFileTest, LinearisationIsTheLinearModelsA) {
  const NonlinearProblem p = LoadNonlinearProblemFile(testing_support::ProblemPath(kDuffing));
  const LpvProblem linear = LoadProblemFile(testing_support::ProblemPath("pumped_oscillator.json"));
  ASSERT_EQ(p.states, (std::vector<std::string>{"x", "v"}));
  ASSERT_EQ(p.parameters.size(), 1u);
  const MatrixFunctionPtr a = MakeFunction(linear.model.a(), 1);
  for (double k : {1.0, 2.5, 9.0}) {
    const Eigen::VectorXd rho = Eigen::VectorXd::Constant(1, k);
    EXPECT_LT((p.linearisation->Evaluate(rho) - a->Evaluate(rho)).norm(), 1e-14) << k;
    EXPECT_LT((p.linearisation->Derivative(rho, 0) - a->Derivative(rho, 0)).norm(), 1e-14) << k;
  }
  const CellBound b = p.linearisation->Bound(Eigen::VectorXd::Constant(1, 1.0), Eigen::VectorXd::Constant(1, 9.0));
  const double at_9 = Eigen::JacobiSVD<Eigen::MatrixXd>(a->Evaluate(Eigen::VectorXd::Constant(1, 9.0))).singularValues()(0);
  EXPECT_GE(b.value, at_9);
  EXPECT_GE(b.slope[0], 1.0);  // |dA/dk| = 1
  ASSERT_EQ(b.curvature.size(), 1u);
  EXPECT_EQ(b.curvature[0], 0.0);  // affine in k
  // The loop evaluates f: f(x, k) = (v, -k x - 0.4 v - 0.05 x^3).
  const NonlinearLoop loop = p.Loop();
  const double x[2] = {2.0, -1.0};
  double xdot[2];
  loop.rhs(Eigen::VectorXd::Constant(1, 3.0), x, xdot);
  EXPECT_DOUBLE_EQ(xdot[0], -1.0);
  EXPECT_DOUBLE_EQ(xdot[1], -3.0 * 2.0 + 0.4 - 0.05 * 8.0);
}

TEST(NonlinearProblemFileTest, FalsifiedLikeItsLinearisationAtTinyAmplitudes) {
  const NonlinearProblem p = LoadNonlinearProblemFile(testing_support::ProblemPath(kDuffing));
  NonlinearFalsifyOptions o;
  o.search.rate = 20.0;
  o.amplitudes = {1e-9, 1.0};
  const NonlinearFalsifyReport r = FalsifyNonlinear(p.Loop(), ScheduleSpace::FromParameters(p.parameters, 20.0), o);
  ASSERT_TRUE(r.linearised.found) << r.linearised.summary;
  ASSERT_EQ(r.runs.size(), 2u);
  EXPECT_NEAR(r.runs[0].growth_rate, r.linearised.simulated_growth_rate, 1e-6);
  EXPECT_TRUE(r.found);
  ASSERT_TRUE(r.runs[1].ok) << r.runs[1].message;
  EXPECT_LT(r.runs[1].growth_rate, r.runs[0].growth_rate - 0.05) << r.summary;
  // The same schedule search as the linear file's.
  FalsifyOptions lo;
  lo.rate = 20.0;
  const FalsifyReport lin = FalsifyModel(LoadProblemFile(testing_support::ProblemPath("pumped_oscillator.json")).model, lo);
  EXPECT_NEAR(lin.growth_rate, r.linearised.growth_rate, 1e-9);
}

TEST(NonlinearProblemFileTest, CommandFalsifiesTheFile) {
  const auto r = testing_support::RunLpv("falsify " + testing_support::ProblemPath(kDuffing) +
                                         " --rate 20 --amplitudes 1e-9,1 --refine 20 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["found"].get<bool>());
  EXPECT_EQ(j["runs"].size(), 2u);
  EXPECT_GT(j["growth_rate"].get<double>(), 0.3);
  EXPECT_EQ(j["rate"], 20.0);
  EXPECT_TRUE(j["schedule"].contains("waypoints"));
  // At the file's own rate bound 1 the loop is not falsified.
  const auto slow = testing_support::RunLpv("falsify " + testing_support::ProblemPath(kDuffing) + " --json");
  ASSERT_EQ(slow.status, 0) << slow.err;
  EXPECT_FALSE(nlohmann::json::parse(slow.out)["found"].get<bool>());
  EXPECT_EQ(testing_support::RunLpv("falsify " + testing_support::ProblemPath(kDuffing) + " --table x.json").status, 2);
  // validate reads the format too.
  const auto v = testing_support::RunLpv("validate " + testing_support::ProblemPath(kDuffing) + " --json");
  ASSERT_EQ(v.status, 0) << v.err;
  const nlohmann::json jv = nlohmann::json::parse(v.out);
  EXPECT_EQ(jv["format"], "lpv-nonlinear/1");
  EXPECT_EQ(jv["linearisation_at_nominal"][1][0].get<double>(), -1.0);  // -k at k = 1
}

// An open-loop plant (problems/nonlinear/duffing_plant.json): f over the
// states, parameters and inputs; the linearisation is df/dx at x = 0, u = 0;
// the falsifier's loop is refused (no controller closes it).
TEST(NonlinearProblemFileTest, PlantsWithInputsParseButAreNoLoop) {
  const NonlinearProblem p = LoadNonlinearProblemFile(testing_support::ProblemPath("nonlinear/duffing_plant.json"));
  ASSERT_EQ(p.inputs, (std::vector<std::string>{"u"}));
  ASSERT_EQ(p.constant_names, (std::vector<std::string>{"c", "h"}));
  EXPECT_EQ(p.constant_values, (std::vector<double>{0.4, 0.5}));
  const double point[6] = {2.0, -1.0, 1.5, 0.25, 0.4, 0.5};  // x, v, k, u, c, h
  EXPECT_DOUBLE_EQ(p.f[1].Evaluate(point, 6), -1.5 * 2.0 + 0.4 - 0.5 * 8.0 + 0.25);
  Eigen::Matrix2d a;
  a << 0.0, 1.0, -1.5, -0.4;
  EXPECT_LT((p.linearisation->Evaluate(Eigen::VectorXd::Constant(1, 1.5)) - a).norm(), 1e-15);
  EXPECT_THROW(p.Loop(), InputError);
  const auto out = testing_support::RunLpv("falsify " + testing_support::ProblemPath("nonlinear/duffing_plant.json"));
  EXPECT_EQ(out.status, 2) << out.out;
  EXPECT_NE(out.err.find("open-loop plant"), std::string::npos) << out.err;
  const auto valid = testing_support::RunLpv("validate " + testing_support::ProblemPath("nonlinear/duffing_plant.json"));
  EXPECT_EQ(valid.status, 0) << valid.err;
  EXPECT_NE(valid.out.find("1 inputs (an open-loop plant)"), std::string::npos) << valid.out;
}

TEST(NonlinearProblemFileTest, RejectsBadFiles) {
  const std::string head = R"({"format": "lpv-nonlinear/1", "parameters": [{"name": "k", "min": 1, "max": 2, "rate": 1}], )";
  auto bad = [&](const std::string& rest, const std::string& field) {
    try {
      ParseNonlinearProblem(head + rest, "test");
      ADD_FAILURE() << "accepted: " << rest;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  bad(R"("states": ["x"], "f": ["-k * x + 1"]})", "f[0]");          // f(0) != 0
  bad(R"("states": ["x"], "f": ["-k * y"]})", "f[0]");              // unknown name
  bad(R"("states": ["x", "v"], "f": ["v"]})", "f");                 // one per state
  bad(R"("states": ["k"], "f": ["-k"]})", "states[0]");             // clashes with a parameter
  bad(R"("states": [], "f": []})", "states");
  bad(R"("states": ["x"], "f": ["-x"], "A": [[0]]})", "A");         // unknown key
  EXPECT_THROW(ParseNonlinearProblem(R"({"format": "lpv-problem/1", "states": ["x"], "f": ["-x"]})", "test"), InputError);
  EXPECT_THROW(ParseNonlinearProblem(R"({"format": "lpv-nonlinear/1", "parameters": [{"name": "k", "min": 2, "max": 1}], "states": ["x"], "f": ["-x"]})", "test"),
               InputError);
  EXPECT_THROW(ParseNonlinearProblem("{not json", "test"), InputError);
  EXPECT_THROW(ParseNonlinearProblem(R"({"format": "lpv-nonlinear/1", "states": ["x"], "f": ["-x"]})", "test"),
               InputError);  // no parameter
  bad(R"("states": ["x"], "inputs": ["x"], "f": ["-x"]})", "inputs[0]");     // clashes with a state
  bad(R"("states": ["x"], "inputs": "u", "f": ["-x + u"]})", "inputs");       // not an array
  bad(R"("states": ["x"], "inputs": ["u"], "f": ["-x + u + 1"]})", "f[0]");  // f(0, rho, 0) != 0
  bad(R"("states": ["x"], "constants": {"x": 1}, "f": ["-x"]})", "constants.x");   // clashes with a state
  bad(R"("states": ["x"], "constants": {"c": "1"}, "f": ["-c * x"]})", "constants.c");
  bad(R"("states": ["x"], "constants": [1], "f": ["-x"]})", "constants");
  bad(R"("states": ["x"], "constants": {"c": 1}, "f": ["c"]})", "f[0]");  // f(0) = c != 0
  EXPECT_FALSE(IsNonlinearProblemText("{not json"));
  EXPECT_TRUE(IsNonlinearProblemText(R"({"format": "lpv-nonlinear/1"})"));
}

TEST(NonlinearProblemFileTest, WrongTypesNameTheFieldAndTheValue) {
  // The typed readers every loader shares (lpv/core/internal/json_values.h):
  // the message says what the value is and quotes it.
  const std::string head = R"({"format": "lpv-nonlinear/1", "parameters": [{"name": "k", "min": 1, "max": 2, "rate": 1}], )";
  const auto error = [&](const std::string& rest) {
    try {
      ParseNonlinearProblem(head + rest, "n.json");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(error(R"("name": 1, "states": ["x"], "f": ["-x"]})"), "n.json: name: expected a string, not a number (got 1)");
  EXPECT_EQ(error(R"("states": ["x", 2], "f": ["-x", "0"]})"),
            "n.json: states[1]: expected a string, not a number (got 2)");
  EXPECT_EQ(error(R"("states": ["x"], "inputs": "u", "f": ["-x + u"]})"),
            "n.json: inputs: expected a JSON list, not a string (got \"u\")");
  EXPECT_EQ(error(R"("states": ["x"], "constants": {"c": "1"}, "f": ["-c * x"]})"),
            "n.json: constants.c: expected a number, not a string (got \"1\")");
  EXPECT_EQ(error(R"("states": ["x"], "constants": {"c": 1e101}, "f": ["-c * x"]})"),
            "n.json: constants.c: magnitude above 1e+100 (change the units) (got 1e+101)");
  EXPECT_EQ(error(R"("states": ["x"], "f": [1]})"), "n.json: f[0]: expected a string, not a number (got 1)");
}

}  // namespace
}  // namespace lpv
