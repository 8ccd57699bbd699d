// Tests of lpv/synthesis/gain_interpolation: stability-preserving interpolation
// of a gain table against plain linear interpolation of K, on the example
// built so that plain interpolation fails between two stable nodes
// (problems/interpolation/two_input_oscillator*.json), on both LMI
// backends; the refined table checked independently (frozen eigenvalues of
// A - Bu K at 401 points, K evaluated by the table as the runtime does); the
// fallback to frozen stability above the certifiable rate; no interpolation
// for an unstable node loop (verified certificate); bad input; the CLI.
#include "lpv/synthesis/gain_interpolation.h"

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>

#include <memory>
#include <nlohmann/json.hpp>

#include "lpv/analysis/closed_loop.h"
#include "lpv/core/error.h"
#include "lpv/lmi/csdp_solver.h"
#include "lpv/lmi/ipopt_solver.h"
#include "lpv/model/problem_file.h"
#include "tests/support/cli_runner.h"

namespace lpv {
namespace {

const std::string kModel = testing_support::ProblemPath("interpolation/two_input_oscillator.json");
const std::string kTable = testing_support::ProblemPath("interpolation/two_input_oscillator_table.json");

std::vector<std::shared_ptr<LmiSolver>> Backends() {
  return {std::shared_ptr<LmiSolver>(MakeIpoptSolver()), std::shared_ptr<LmiSolver>(MakeCsdpSolver())};
}

// The plant's closed loop with K(rho), written out here from the file's
// numbers: A = [[0, 1], [-(1 + rho), 0]], Bu = diag(1, 1 + rho).
double Abscissa(double rho, const Eigen::MatrixXd& K) {
  Eigen::Matrix2d A, B;
  A << 0, 1, -(1 + rho), 0;
  B << 1, 0, 0, 1 + rho;
  return Eigen::EigenSolver<Eigen::MatrixXd>(A - B * K).eigenvalues().real().maxCoeff();
}

LpvProblem WithRate(double rate) {
  std::string text = testing_support::ReadTextFile(kModel);
  const std::string from = "\"rate\": 0.3";
  text.replace(text.find(from), from.size(), "\"rate\": " + std::to_string(rate));
  return ParseProblem(text, "two-input oscillator");
}

TEST(InterpolationTest, PreservesStabilityWherePlainInterpolationFails) {
  const LpvProblem problem = LoadProblemFile(kModel);
  const GainTable table = GainTable::Load(kTable);
  // The premise, independently of the library: both node loops are stable
  // and the plain interpolation of K is not (rho = 0.5: abscissa 0.25).
  EXPECT_LT(Abscissa(0.0, table.node(0).K), 0.0);
  EXPECT_LT(Abscissa(1.0, table.node(1).K), 0.0);
  EXPECT_GT(Abscissa(0.5, 0.5 * (table.node(0).K + table.node(1).K)), 0.2);
  for (const auto& solver : Backends()) {
    InterpolationOptions o;
    o.falsifier.random_starts = 4;
    const InterpolationReport r = InterpolateTable(problem.model, table, *solver, o);
    ASSERT_EQ(r.verdict, Verdict::kFeasible) << solver->name() << ": " << r.summary;
    EXPECT_EQ(r.level, InterpolationLevel::kRateBounded);
    // The LMI's optimum against CVXOPT 1.3 on the same LMI (8 intervals, 9
    // samples per cell, I/1e4 <= Y_c <= I;
    // notebooks/interpolation_cross_check.py): t* = 0.15699736; 1e-6
    // relative covers both solvers' default tolerances (1e-8 here, ~1e-7
    // for CVXOPT).
    EXPECT_NEAR(r.lmi_margin, 0.15699736, 1e-6 * 0.157) << solver->name();
    EXPECT_EQ(r.preserved.guarantee, CertificateGuarantee::kWholeSetRefinement);
    EXPECT_TRUE(r.preserved.frozen.stable);
    // Plain interpolation: frozen unstable, no certificate, and the
    // falsifier's CVODE-confirmed growth at least the frozen abscissa.
    EXPECT_FALSE(r.plain.frozen.stable);
    EXPECT_NE(r.plain.verdict, Verdict::kFeasible);
    ASSERT_TRUE(r.falsified);
    EXPECT_TRUE(r.plain_falsify.found);
    EXPECT_GT(r.plain_falsify.growth_rate, 0.2);
    // No destabilising schedule for the certified loop (a certificate at
    // 0.3 /s that the falsifier broke would be a bug).
    EXPECT_FALSE(r.preserved_falsify.found) << r.preserved_falsify.summary;
    // The refined table, as the runtime evaluates it: the node gains kept,
    // every frozen loop stable on a grid 50 times finer than the table's.
    ASSERT_TRUE(r.table);
    EXPECT_EQ(r.table->grid().size(), 9u);
    EXPECT_LT(r.node_deviation, 1e-12);
    const MatrixFunctionPtr K = GainFunction(*r.table);
    double worst = -1e300;
    for (int i = 0; i <= 400; ++i) {
      Eigen::VectorXd rho(1);
      rho << i / 400.0;
      worst = std::max(worst, Abscissa(rho(0), K->Evaluate(rho)));
    }
    EXPECT_LT(worst, -0.1) << solver->name();
  }
}

TEST(InterpolationTest, FallsBackToFrozenStabilityAboveTheCertifiableRate) {
  // At |rho'| <= 5 /s no nodal Y exists with the rate term (CVXOPT puts
  // the largest feasible rate of this LMI at 0.596 /s with 21 samples per
  // cell), but one does for frozen parameters.
  const LpvProblem problem = WithRate(5.0);
  InterpolationOptions o;
  o.falsify = false;
  const auto solver = MakeIpoptSolver();
  const InterpolationReport r = InterpolateTable(problem.model, GainTable::Load(kTable), *solver, o);
  EXPECT_EQ(r.level, InterpolationLevel::kFrozen) << r.summary;
  EXPECT_TRUE(r.preserved.frozen.stable);
  EXPECT_FALSE(r.plain.frozen.stable);
}

TEST(InterpolationTest, UnstableNodeHasNoInterpolationWithAVerifiedCertificate) {
  const LpvProblem problem = LoadProblemFile(kModel);
  const GainTable given = GainTable::Load(kTable);
  std::vector<GainNode> nodes = given.nodes();
  nodes[1].K = -nodes[1].K;  // A - Bu K at rho = 1 is then unstable
  ASSERT_GT(Abscissa(1.0, nodes[1].K), 0.0);
  const GainTable table(given.name(), 1, given.grid(), given.states(), given.inputs(), given.references(), nodes);
  for (const auto& solver : Backends()) {
    InterpolationOptions o;
    o.falsify = false;
    const InterpolationReport r = InterpolateTable(problem.model, table, *solver, o);
    EXPECT_EQ(r.verdict, Verdict::kInfeasible) << solver->name() << ": " << r.summary;
    EXPECT_EQ(r.level, InterpolationLevel::kNone);
    EXPECT_EQ(r.lmi_verdict.verdict, Verdict::kInfeasible);
    EXPECT_FALSE(r.table);
  }
}

TEST(InterpolationTest, TwoParameterTableKeepsItsCertificate) {
  // The gridded pitch axis (airspeed x altitude, 3 x 2 nodes, both rates
  // bounded): plain interpolation is already certified; the refined table
  // (17 x 9 nodes) keeps the node gains and is certified too.
  const LpvProblem problem = LoadProblemFile(testing_support::ProblemPath("gridded_pitch_axis.json"));
  const GainTable table = GainTable::Load(testing_support::ProblemPath("gridded_pitch_axis_table.json"));
  InterpolationOptions o;
  o.falsify = false;
  const auto solver = MakeIpoptSolver();
  const InterpolationReport r = InterpolateTable(problem.model, table, *solver, o);
  ASSERT_TRUE(r.table) << r.summary;
  EXPECT_EQ(r.level, InterpolationLevel::kRateBounded);
  EXPECT_EQ(r.table->grid().size(), 17u * 9u);
  EXPECT_LT(r.node_deviation, 1e-12);
  EXPECT_EQ(r.plain.verdict, Verdict::kFeasible);
  EXPECT_EQ(r.verdict, Verdict::kFeasible) << r.summary;
}

TEST(InterpolationTest, RejectsBadInput) {
  const LpvProblem problem = LoadProblemFile(kModel);
  const GainTable table = GainTable::Load(kTable);
  const auto solver = MakeIpoptSolver();
  InterpolationOptions o;
  o.table_subdivisions = 0;
  EXPECT_THROW(InterpolateTable(problem.model, table, *solver, o), InputError);
  o = InterpolationOptions();
  o.decay_rate = -1.0;
  EXPECT_THROW(InterpolateTable(problem.model, table, *solver, o), InputError);
  // A table over another parameter; a plant without Bu.
  const GainTable pitch = GainTable::Load(testing_support::ProblemPath("gridded_pitch_axis_table.json"));
  EXPECT_THROW(InterpolateTable(problem.model, pitch, *solver, InterpolationOptions()), InputError);
  // (The plant without Bu must fail for that reason, not for the table.)
  const LpvProblem no_bu = ParseProblem(R"({"format": "lpv-problem/1", "name": "no Bu",
    "parameters": [{"name": "rho", "min": 0, "max": 1, "rate": 0.3, "grid": [0, 1]}],
    "states": [{"name": "x1", "unit": "m"}, {"name": "x2", "unit": "m/s"}],
    "A": {"affine": {"1": [[0, 1], [-1, 0]], "rho": [[0, 0], [-1, 0]]}}})", "no Bu");
  try {
    InterpolateTable(no_bu.model, table, *solver, InterpolationOptions());
    ADD_FAILURE() << "no exception";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("Bu"), std::string::npos) << e.what();
  }
}

TEST(InterpolationTest, CommandLine) {
  const std::string out = testing_support::ScratchPath("preserved.json");
  const auto r = testing_support::RunLpv("interpolate " + kModel + " --table " + kTable + " --table-out " + out + " --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["verdict"], "feasible");
  EXPECT_EQ(j["level"], "rate-bounded");
  EXPECT_EQ(j["plain"]["frozen_stable"], false);
  EXPECT_EQ(j["plain"]["falsified"], true);
  EXPECT_EQ(j["preserved"]["frozen_stable"], true);
  EXPECT_EQ(j["preserved"]["falsified"], false);
  // The written table is what `lpv certify --table` certifies.
  const auto c = testing_support::RunLpv("certify " + kModel + " --table " + out + " --lyapunov affine --json");
  ASSERT_EQ(c.status, 0) << c.err;
  EXPECT_EQ(nlohmann::json::parse(c.out)["verdict"], "feasible");
  std::remove(out.c_str());
  EXPECT_EQ(testing_support::RunLpv("interpolate " + kModel).status, 2);  // no --table
  EXPECT_EQ(testing_support::RunLpv("interpolate " + kModel + " --table " + kTable + " --subdivisions 0").status, 2);
  EXPECT_EQ(testing_support::RunLpv("interpolate " + kModel + " --table /nonexistent.json").status, 2);
}

// The defect report's case (tests/data/missile): the missile's pole-placement
// table at |aoa'| <= 1.2 /s. No nodal Y exists at that rate, only for frozen
// parameters, and the refined table's loop is not certified at the rate
// (the report's falsifier destabilised it, growth 0.0104 /s, but not the
// given table): it must not be written under the requested name, and the
// command exits 3 with what it could and could not show.
TEST(InterpolationTest, UncertifiedRefinementIsNotWritten) {
  const std::string data = std::string(LPV_SOURCE_DIR) + "/tests/data/missile/";
  const std::string model = testing_support::ScratchPath("missile_rate_1.2.json");
  {
    std::ifstream in(data + "missile.json");
    std::stringstream text;
    text << in.rdbuf();
    std::string json = text.str();
    const std::size_t at = json.find("\"rate\": 10");
    ASSERT_NE(at, std::string::npos);
    json.replace(at, std::string("\"rate\": 10").size(), "\"rate\": 1.2");
    std::ofstream(model) << json;
  }
  const std::string out = testing_support::ScratchPath("refined_missile.json");
  std::remove(out.c_str());
  const auto r = testing_support::RunLpv("interpolate " + model + " --table " + data + "missile_pp.json --no-falsify --table-out " +
                                         out + " --json");
  EXPECT_EQ(r.status, 3) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["level"], "frozen");
  EXPECT_EQ(j["stability_preserving"], false);
  EXPECT_EQ(j["written"], false);
  EXPECT_NE(j["verdict"], "feasible");
  EXPECT_GE(j["findings"].size(), 3u);
  EXPECT_FALSE(std::ifstream(out).good()) << "an uncertified table was written";
  // The same run in text form says so on stderr; without --table-out it is
  // an analysis that ran (exit 0).
  const auto text = testing_support::RunLpv("interpolate " + model + " --table " + data + "missile_pp.json --no-falsify --table-out " + out);
  EXPECT_EQ(text.status, 3);
  EXPECT_NE(text.err.find("not written"), std::string::npos) << text.err;
  EXPECT_NE(text.out.find("frozen parameters only"), std::string::npos) << text.out;
  EXPECT_EQ(testing_support::RunLpv("interpolate " + model + " --table " + data + "missile_pp.json --no-falsify").status, 0);
  // An output path that cannot be written is refused before any work.
  EXPECT_EQ(testing_support::RunLpv("interpolate " + model + " --table " + data + "missile_pp.json --table-out /nonexistent/x.json").status, 2);
  std::remove(model.c_str());
}

}  // namespace
}  // namespace lpv
