// The registered-plant interface (lpv/plant): registration rules, the
// campaign part derived from the plant, the workflows' closed loop checked
// by hand on a toy plant, and the lesson reached through the interface.
#include "lpv/plant/registered_plant.h"

#include <gtest/gtest.h>

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "lpv/core/error.h"
#include "lpv/lmi/ipopt_solver.h"
#include "lpv/plant/plant_synthesis.h"
#include "lpv/plant/plant_workflows.h"
#include "lpv/sim/rk4_integrator.h"
#include "examples/lesson/lesson_design.h"
#include "examples/lesson/lesson_registration.h"

namespace lpv {
namespace {

// A toy plant: x1' = x2, x2' = -(1 + rho) x1 - x2 + u over rho in [0, 1];
// its design table K(rho) = [rho, 1] at the nodes (Kr = 1).
GainTable ToyTable(const std::vector<double>& nodes) {
  std::vector<GainNode> gain_nodes;
  for (double rho : nodes) {
    GainNode n;
    n.K = Eigen::MatrixXd(1, 2);
    n.K << rho, 1.0;
    n.Kr = Eigen::MatrixXd::Ones(1, 1);
    n.x_trim = Eigen::VectorXd::Zero(2);
    n.u_trim = Eigen::VectorXd::Zero(1);
    gain_nodes.push_back(n);
  }
  return GainTable("toy", 1, RectilinearGrid({GridAxis{"rho", "1", nodes}}),
                   SignalList({{"x1", ""}, {"x2", ""}}, "toy states"), SignalList({{"u", ""}}, "inputs"), SignalList({{"r", ""}}, "references"),
                   std::move(gain_nodes));
}

RegisteredPlant ToyPlant(const std::string& name) {
  RegisteredPlant p;
  p.name = name;
  p.description = "a toy oscillator";
  p.title = "toy";
  p.design_name = "toy table";
  p.state_names = {"x1", "x2"};
  p.default_nodes = {0.0, 1.0};
  p.validate_nodes = [](const std::vector<double>& nodes, const std::string& source) {
    for (double v : nodes) {
      if (!(v >= 0.0 && v <= 1.0)) ThrowInputError(source, "nodes", "must lie in [0, 1]");
    }
  };
  p.default_rate = 0.5;
  p.parameters = [](double rate, const std::vector<double>& nodes) {
    return ParameterSet({Parameter("rho", "1", 0.0, 1.0, std::nullopt, RateBound::Symmetric(rate), nodes, "toy",
                                   "rho")});
  };
  Eigen::MatrixXd a0(2, 2), a1(2, 2);
  a0 << 0, 1, -1, -1;
  a1 << 0, 0, -1, 0;
  p.state_matrix = MakePolynomialFunction({{{0}, a0}, {{1}, a1}}, Eigen::VectorXd::Zero(1), Eigen::VectorXd::Ones(1));
  Eigen::MatrixXd b(2, 1);
  b << 0, 1;
  p.input_matrix = MakeConstantFunction(b, 1);
  p.design_table = ToyTable;
  p.check_table = [](const GainTable& table, const std::string& source) {
    if (table.n_states() != 2) ThrowInputError(source, "states", "the toy plant has 2 states");
  };
  p.nonlinear_loop = [](std::shared_ptr<const GainTable>) { return NonlinearLoop{}; };
  p.simulate = [](const PlantSimulationRequest& r, Integrator&) { return PlantSimulation{r.table, {}}; };
  p.trace_csv = [](const SimulationTrace&) { return CsvTable{}; };
  return p;
}

TEST(RegisteredPlantTest, RefusesReservedOrEmptyNamesAndMissingParts) {
  EXPECT_THROW(RegisterPlant(ToyPlant("")), std::invalid_argument);
  EXPECT_THROW(RegisterPlant(ToyPlant("model")), std::invalid_argument);
  RegisteredPlant no_sim = ToyPlant("toy-no-sim");
  no_sim.simulate = nullptr;
  EXPECT_THROW(RegisterPlant(no_sim), std::invalid_argument);
  RegisteredPlant no_matrix = ToyPlant("toy-no-matrix");
  no_matrix.input_matrix = nullptr;
  EXPECT_THROW(RegisterPlant(no_matrix), std::invalid_argument);
  EXPECT_EQ(FindPlant("toy-no-sim"), nullptr);
  EXPECT_EQ(FindPlant("toy-no-matrix"), nullptr);
}

TEST(RegisteredPlantTest, FoundByNameAndListed) {
  RegisterPlant(ToyPlant("toy-listed"));
  const RegisteredPlant* p = FindPlant("toy-listed");
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(p->description, "a toy oscillator");
  const std::vector<std::string> names = PlantNames();
  EXPECT_NE(std::find(names.begin(), names.end(), "toy-listed"), names.end());
  EXPECT_NE(PlantNameList().find("toy-listed"), std::string::npos);
  // Without a campaign part no campaign plant of that name exists.
  EXPECT_EQ(FindCampaignPlant("toy-listed"), nullptr);
}

TEST(RegisteredPlantTest, ClosedLoopIsTheInterpolatedTableOnTheLinearisation) {
  const RegisteredPlant plant = ToyPlant("toy-loop");
  const GainTable table = ToyTable({0.0, 1.0});
  const MatrixFunctionPtr closed = PlantClosedLoop(plant, table);
  // rho = 0.25: K = [0.25, 1] (linear between the nodes), A = [[0, 1], [-1.25, -1]].
  Eigen::MatrixXd expected(2, 2);
  expected << 0, 1, -1.5, -2;
  EXPECT_LT((closed->Evaluate(Eigen::VectorXd::Constant(1, 0.25)) - expected).norm(), 1e-15);
  EXPECT_EQ(PlantTableNodes(plant, table, "t.json"), (std::vector<double>{0.0, 1.0}));
  // A table of the wrong shape is refused with the plant's message.
  GainNode wide;
  wide.K = Eigen::MatrixXd::Zero(1, 3);
  wide.Kr = Eigen::MatrixXd::Zero(1, 0);
  wide.x_trim = Eigen::VectorXd::Zero(3);
  wide.u_trim = Eigen::VectorXd::Zero(1);
  const GainTable three("three", 1, RectilinearGrid({GridAxis{"rho", "1", {0.5}}}),
                        SignalList({{"a", ""}, {"b", ""}, {"c", ""}}, "states"), SignalList({{"u", ""}}, "inputs"), SignalList({}, "references"),
                        {wide});
  try {
    PlantTableNodes(plant, three, "t.json");
    ADD_FAILURE() << "a 3-state table was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("the toy plant has 2 states"), std::string::npos) << e.what();
  }
}

TEST(RegisteredPlantTest, ToyLoopCertifiedAtItsRate) {
  // A - Bu K = [[0, 1], [-1 - 2 rho, -2]] on [0, 1] (K linear, exact between
  // the nodes), affine in rho, so a constant P certifying both ends
  // certifies every rate. One exists: P = [[3.124, 0.875], [0.875, 1]]
  // gives max eig(A_i' P + P A_i) = -1.54 at rho = 0 and 1 (numpy grid
  // search over P), so the verdict must be feasible; a failure here means
  // the plant's matrices or table did not reach the certification.
  const RegisteredPlant plant = ToyPlant("toy-certify");
  std::unique_ptr<LmiSolver> solver = MakeIpoptSolver();
  TableLoopCertificationOptions o;
  o.classes = {LyapunovClass::Parse("constant")};
  o.search_rates = false;
  const TableLoopCertificationReport r = CertifyPlantTable(plant, ToyTable({0.0, 1.0}), 0.5, *solver, o);
  ASSERT_EQ(r.classes.size(), 1u);
  EXPECT_EQ(r.classes[0].report.verdict, Verdict::kFeasible) << r.classes[0].report.summary;
}

TEST(RegisteredPlantTest, LessonRegistersPlantAndCampaignPart) {
  lesson::RegisterLesson();
  const RegisteredPlant* plant = FindPlant("lesson");
  ASSERT_NE(plant, nullptr);
  EXPECT_EQ(plant->state_names, (std::vector<std::string>{"position", "rate"}));
  const RegisteredCampaignPlant* campaign = FindCampaignPlant("lesson");
  ASSERT_NE(campaign, nullptr);
  EXPECT_EQ(campaign->states, 2u);
  EXPECT_EQ(campaign->default_nodes, plant->default_nodes);
  // The campaign's table is the plant's design.
  const std::shared_ptr<const GainTable> t = campaign->make_table({0.0, 0.5, 1.0});
  const GainTable d = lesson::MakeLessonGainTable({0.0, 0.5, 1.0});
  for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(t->node(i).K, d.node(i).K);
  // A table with a node outside the envelope [0, 1], through the interface.
  EXPECT_THROW(PlantTableNodes(*plant, ToyTable({0.0, 2.0}), "t.json"), InputError);
  // The lesson's own design passes.
  EXPECT_EQ(PlantTableNodes(*plant, d, "t.json"), (std::vector<double>{0.0, 0.5, 1.0}));
}

TEST(RegisteredPlantTest, LessonSimulationThroughTheInterfaceRunsTheDesign) {
  lesson::RegisterLesson();
  const RegisteredPlant& plant = *FindPlant("lesson");
  PlantSimulationRequest request;
  request.duration = 1.0;
  request.record = true;
  Rk4Integrator rk4;
  const PlantSimulation run = plant.simulate(request, rk4);
  EXPECT_EQ(run.result.status, SimulationStatus::kCompleted);
  EXPECT_EQ(run.result.metrics.samples, 501u);  // dt 0.002 s (the default) over 1 s
  ASSERT_NE(run.table, nullptr);
  EXPECT_EQ(run.table->grid().axis(0).points, plant.default_nodes);
  const CsvTable csv = plant.trace_csv(run.result.trace);
  EXPECT_EQ(csv.rows.rows(), 501);
  EXPECT_EQ(csv.header.front(), "time");
}

}  // namespace
}  // namespace lpv
