// The lesson's scenario through the lpv runtime (ScheduleConditioner ->
// ScheduledController -> ClosedLoopSimulator) against the lesson's printed
// numbers and against the plain transcription in lesson_reference.
#include "examples/lesson/lesson_scenario.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "lpv/core/error.h"
#include "lpv/sim/csv_writer.h"
#include "lpv/sim/cvode_factory.h"
#include "lpv/sim/rk4_integrator.h"
#include "examples/lesson/lesson_design.h"
#include "examples/lesson/lesson_reference.h"

namespace lpv::lesson {
namespace {

// The lesson's printed output (§10 Python and §11 C++ programs, printed with
// 6 decimals; confirmed by compiling the lesson's C++):
//   RMS tracking error: 0.069618, Peak absolute error: 0.136925,
//   Peak absolute control: 1.506193.
constexpr double kPrintedRms = 0.069618;
constexpr double kPrintedPeakError = 0.136925;
constexpr double kPrintedPeakControl = 1.506193;
// Printed to 6 decimals: the true value is within 5e-7 of the print; 1e-6
// allows that rounding and nothing more.
constexpr double kPrintTolerance = 1e-6;

TEST(LessonScenarioTest, NodeGainsAreTheClosedFormDesign) {
  LessonScenario scenario;
  const std::vector<LessonNodeGains>& gains = scenario.node_gains();
  ASSERT_EQ(gains.size(), 3u);
  // Closed form (§4.1): e.g. rho = 0: wn = 2.2, k1 = 4.84 - 1.4, k2 = 3.74 - 0.8,
  // kr = 4.84. Only a few roundings in the formulas: 1e-12.
  const double expected[3][4] = {
      {0.0, 3.44, 2.94, 4.84}, {0.5, 3.99, 3.15, 5.60}, {1.0, 4.212, 2.808, 5.832}};
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(gains[i].rho, expected[i][0]);
    EXPECT_NEAR(gains[i].k1, expected[i][1], 1e-12) << "node " << i;
    EXPECT_NEAR(gains[i].k2, expected[i][2], 1e-12) << "node " << i;
    EXPECT_NEAR(gains[i].kr, expected[i][3], 1e-12) << "node " << i;
  }
  // The runtime's table holds the same numbers.
  const GainTable& table = scenario.table();
  ASSERT_EQ(table.nodes().size(), 3u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(table.node(i).K(0, 0), gains[i].k1);
    EXPECT_EQ(table.node(i).K(0, 1), gains[i].k2);
    EXPECT_EQ(table.node(i).Kr(0, 0), gains[i].kr);
  }
  EXPECT_EQ(table.states()[0].name, "position");
  EXPECT_EQ(table.states()[1].name, "rate");
}

TEST(LessonScenarioTest, Rk4MatchesTheLessonsPrintedMetrics) {
  Rk4Integrator rk4;
  const SimulationResult result = RunLessonScenario(LessonScenarioOptions{}, rk4);
  ASSERT_EQ(result.status, SimulationStatus::kCompleted);
  EXPECT_EQ(result.metrics.samples, 20001u);  // N = llround(40 / 0.002) = 20000, k = 0..N
  EXPECT_NEAR(result.metrics.rms_error, kPrintedRms, kPrintTolerance);
  EXPECT_NEAR(result.metrics.peak_error, kPrintedPeakError, kPrintTolerance);
  EXPECT_NEAR(result.metrics.peak_control, kPrintedPeakControl, kPrintTolerance);
  // |u| peaks at 1.5 < 8: the limit is never reached.
  EXPECT_EQ(result.metrics.saturation_time, 0.0);
  // The metrics recomputed from the recorded trace are the streamed ones.
  const TrackingMetrics recomputed = ComputeMetrics(result.trace, 0.002);
  EXPECT_EQ(recomputed.rms_error, result.metrics.rms_error);
  EXPECT_EQ(recomputed.peak_error, result.metrics.peak_error);
  EXPECT_EQ(recomputed.peak_control, result.metrics.peak_control);
}

TEST(LessonScenarioTest, CvodeMatchesTheLessonsPrintedMetrics) {
  CvodeOptions options;
  options.rtol = 1e-8;
  options.atol = 1e-10;
  auto cvode = MakeCvodeIntegrator(options);
  LessonScenarioOptions scenario;
  scenario.record = false;
  const SimulationResult result = RunLessonScenario(scenario, *cvode);
  ASSERT_EQ(result.status, SimulationStatus::kCompleted) << ToString(result.integration_status);
  // CVODE integrates the same held-input intervals as RK4 to rtol 1e-8; RK4's
  // own error at dt = 0.002 is ~1e-12, so the metrics agree far inside 1e-4
  // (the brief's bound; measured differences are reported in the log).
  EXPECT_NEAR(result.metrics.rms_error, kPrintedRms, 1e-4);
  EXPECT_NEAR(result.metrics.peak_error, kPrintedPeakError, 1e-4);
  EXPECT_NEAR(result.metrics.peak_control, kPrintedPeakControl, 1e-4);
  const ReferenceMetrics reference = RunLessonReference(DefaultLessonNodes(), 0.002, 40.0);
  std::printf("cvode - reference: rms %.3e, peak error %.3e, peak control %.3e\n",
              result.metrics.rms_error - reference.rms_error,
              result.metrics.peak_error - reference.peak_error,
              result.metrics.peak_control - reference.peak_control);
  // Measured with the plant's analytic Jacobian (and identically with the
  // finite-difference Jacobian it replaced): rms +1.808e-07, peak error
  // +2.955e-08, peak control -6.414e-07. The Jacobian only steers the
  // Newton iteration; the error test fixes the accuracy.
  EXPECT_NEAR(result.metrics.rms_error, reference.rms_error, 1e-6);
  EXPECT_NEAR(result.metrics.peak_error, reference.peak_error, 1e-6);
  EXPECT_NEAR(result.metrics.peak_control, reference.peak_control, 1e-6);
  // One Jacobian evaluation per interval at least (CVodeReInit forces it);
  // the lesson's plant provides it analytically, so the 165159 steps cost
  // 305175 Derivative calls (345175 with finite differences).
  EXPECT_GE(result.integrator_stats.jacobian_evaluations, 20000u);
  EXPECT_TRUE(result.trace.samples() == 0);  // record = false keeps no trace
}

TEST(LessonScenarioTest, AxisJacobianIsTheDerivativesExactJacobian) {
  LessonAxisPlant plant;
  const double u[1] = {1.5};
  double jacobian[4] = {};
  for (const double rho : {0.0, 0.37, 1.0}) {
    for (const double x1 : {-2.0, 0.0, 0.3, 1.7}) {
      const double x[2] = {x1, -0.4};
      const double p[1] = {rho};
      ASSERT_TRUE(plant.Jacobian(0.0, x, u, p, jacobian));
      // Central differences with step 1e-5: the cubic term's truncation
      // error is 0.08 * h^2 = 8e-12 and the rounding about 1e-16 / 1e-5 =
      // 1e-11 for |f| < 10, so 1e-9 separates a correct Jacobian from a
      // wrong one (for instance a missing 3 x1^2 factor) with room.
      const double h = 1e-5;
      for (int j = 0; j < 2; ++j) {
        double plus[2] = {x[0], x[1]}, minus[2] = {x[0], x[1]};
        plus[j] += h;
        minus[j] -= h;
        double f_plus[2], f_minus[2];
        plant.Derivative(0.0, plus, u, p, f_plus);
        plant.Derivative(0.0, minus, u, p, f_minus);
        for (int i = 0; i < 2; ++i) {
          EXPECT_NEAR(jacobian[i + 2 * j], (f_plus[i] - f_minus[i]) / (2.0 * h), 1e-9)
              << "d f" << i << " / d x" << j << " at rho " << rho << ", x1 " << x1;
        }
      }
    }
  }
}

struct Case {
  std::vector<double> nodes;
  double dt;
  double duration;
};

// Same arithmetic as the reference (same formulas in the same order; the only
// difference allowed is how the interpolation finds the cell and forms its
// weights, a few roundings per sample that the stable loop does not amplify):
// metrics agree to 1e-9.
constexpr double kReferenceTolerance = 1e-9;

TEST(LessonScenarioTest, AgreesWithTheReferenceOverNodesStepsAndDurations) {
  const std::vector<Case> cases = {
      {{0.0, 1.0}, 0.002, 40.0},      {{0.0, 0.25, 0.5, 0.75, 1.0}, 0.002, 40.0},
      {{0.2, 0.5, 0.8}, 0.002, 40.0}, {{0.0, 0.1, 0.35, 0.9, 1.0}, 0.002, 40.0},  // non-uniform
      {{0.0, 0.5, 1.0}, 0.001, 40.0}, {{0.0, 0.5, 1.0}, 0.005, 40.0},
      {{0.0, 0.5, 1.0}, 0.01, 40.0},  {{0.0, 0.5, 1.0}, 0.002, 10.0},
      {{0.0, 0.3, 1.0}, 0.005, 25.0},
  };
  for (const Case& c : cases) {
    std::ostringstream label;
    label << "nodes";
    for (double rho : c.nodes) label << ' ' << rho;
    label << ", dt " << c.dt << ", T " << c.duration;
    LessonScenarioOptions options;
    options.nodes = c.nodes;
    options.dt = c.dt;
    options.duration = c.duration;
    options.record = false;
    Rk4Integrator rk4;
    const SimulationResult result = RunLessonScenario(options, rk4);
    ASSERT_EQ(result.status, SimulationStatus::kCompleted) << label.str();
    const ReferenceMetrics reference = RunLessonReference(c.nodes, c.dt, c.duration);
    EXPECT_EQ(result.metrics.samples, reference.samples) << label.str();
    EXPECT_NEAR(result.metrics.rms_error, reference.rms_error, kReferenceTolerance) << label.str();
    EXPECT_NEAR(result.metrics.peak_error, reference.peak_error, kReferenceTolerance)
        << label.str();
    EXPECT_NEAR(result.metrics.peak_control, reference.peak_control, kReferenceTolerance)
        << label.str();
  }
}

TEST(LessonScenarioTest, DifferentNodeListsGiveDifferentLoops) {
  // Guards the comparison above against a runtime that ignores its nodes.
  const ReferenceMetrics three = RunLessonReference({0.0, 0.5, 1.0}, 0.002, 40.0);
  const ReferenceMetrics two = RunLessonReference({0.0, 1.0}, 0.002, 40.0);
  EXPECT_GT(std::abs(three.rms_error - two.rms_error), 1e-6);
}

std::vector<std::vector<double>> ParseCsv(const std::string& text, std::string* header) {
  std::istringstream in(text);
  std::getline(in, *header);
  std::vector<std::vector<double>> rows;
  std::string line;
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::istringstream fields(line);
    std::string field;
    while (std::getline(fields, field, ',')) row.push_back(std::stod(field));
    rows.push_back(row);
  }
  return rows;
}

TEST(LessonScenarioTest, CsvTraceEqualsTheReferenceSampleBySample) {
  Rk4Integrator rk4;
  const SimulationResult result = RunLessonScenario(LessonScenarioOptions{}, rk4);
  ASSERT_EQ(result.status, SimulationStatus::kCompleted);
  std::ostringstream lpv_csv;
  WriteCsv(lpv_csv, LessonCsvTable(result.trace), 12);

  std::vector<ReferenceRow> reference_rows;
  RunLessonReference(DefaultLessonNodes(), 0.002, 40.0, &reference_rows);
  CsvTable reference_table;
  reference_table.header = LessonCsvHeader();
  reference_table.rows.resize(static_cast<Eigen::Index>(reference_rows.size()), 11);
  for (std::size_t k = 0; k < reference_rows.size(); ++k) {
    for (int j = 0; j < 11; ++j)
      reference_table.rows(static_cast<Eigen::Index>(k), j) = reference_rows[k][j];
  }
  std::ostringstream reference_csv;
  WriteCsv(reference_csv, reference_table, 12);

  std::string lpv_header, reference_header;
  const auto lpv_rows = ParseCsv(lpv_csv.str(), &lpv_header);
  const auto ref_rows = ParseCsv(reference_csv.str(), &reference_header);
  EXPECT_EQ(lpv_header,
            "time,reference,position,rate,tracking_error,control,rho_raw,rho_filtered,k1,k2,kr");
  EXPECT_EQ(lpv_header, reference_header);
  ASSERT_EQ(lpv_rows.size(), 20001u);
  ASSERT_EQ(lpv_rows.size(), ref_rows.size());
  // Every value of every sample: 12 significant digits are printed; the two
  // computations agree to ~1e-15 (same arithmetic), so the printed values
  // differ by at most one unit in the 12th digit (|value| < 10 here: 1e-11).
  std::size_t identical_lines = 0;
  for (std::size_t k = 0; k < lpv_rows.size(); ++k) {
    ASSERT_EQ(lpv_rows[k].size(), 11u) << "row " << k;
    ASSERT_EQ(ref_rows[k].size(), 11u) << "row " << k;
    for (int j = 0; j < 11; ++j) {
      ASSERT_NEAR(lpv_rows[k][j], ref_rows[k][j], 1e-11) << "row " << k << " column " << j;
    }
  }
  // And in memory, before printing, the traces agree to 1e-12 (same reason
  // as kReferenceTolerance, without the print rounding; typically equal).
  const CsvTable lpv_table = LessonCsvTable(result.trace);
  double max_difference = 0.0;
  for (std::size_t k = 0; k < reference_rows.size(); ++k) {
    bool same = true;
    for (int j = 0; j < 11; ++j) {
      const double difference =
          std::abs(lpv_table.rows(static_cast<Eigen::Index>(k), j) - reference_rows[k][j]);
      max_difference = std::max(max_difference, difference);
      same = same && difference == 0.0;
    }
    identical_lines += same ? 1 : 0;
  }
  EXPECT_LE(max_difference, 1e-12);
  std::printf("trace: max |lpv - reference| = %.3e, %zu of %zu samples bit-identical\n",
              max_difference, identical_lines, reference_rows.size());
}

TEST(LessonScenarioTest, RejectsBadOptions) {
  LessonScenarioOptions options;
  options.nodes = {0.0};
  EXPECT_THROW(LessonScenario{options}, InputError);
  options.nodes = {0.5, 0.5};
  EXPECT_THROW(LessonScenario{options}, InputError);
  options.nodes = DefaultLessonNodes();
  options.dt = 0.0;
  EXPECT_THROW(LessonScenario{options}, InputError);
  options.dt = 50.0;
  EXPECT_THROW(LessonScenario{options}, InputError);
  options.dt = 0.002;
  options.duration = -1.0;
  EXPECT_THROW(LessonScenario{options}, InputError);
}

TEST(LessonScenarioTest, RunsAGivenTableAndRejectsOtherShapes) {
  // The design's own table given explicitly: the same run, bit for bit.
  LessonScenarioOptions options;
  options.table = std::make_shared<const GainTable>(MakeLessonGainTable(DefaultLessonNodes()));
  Rk4Integrator a, b;
  const SimulationResult given = RunLessonScenario(options, a);
  const SimulationResult design = RunLessonScenario(LessonScenarioOptions{}, b);
  EXPECT_EQ(given.metrics.rms_error, design.metrics.rms_error);
  EXPECT_EQ(given.final_state, design.final_state);
  // A table over [0, 2] leaves the envelope; one without a reference has
  // no Kr for the lesson's command.
  const GainTable wide = MakeLessonGainTable({0.0, 1.0});
  std::vector<GainNode> nodes = wide.nodes();
  RectilinearGrid outside({{"rho", "", {0.0, 2.0}}});
  options.table = std::make_shared<const GainTable>("wide", 1, outside, wide.states(), wide.inputs(), wide.references(), nodes);
  EXPECT_THROW(LessonScenario{options}, InputError);
  for (GainNode& n : nodes) n.Kr = Eigen::MatrixXd::Zero(1, 0);
  options.table = std::make_shared<const GainTable>("no reference", 1, wide.grid(), wide.states(), wide.inputs(), SignalList(), nodes);
  EXPECT_THROW(LessonScenario{options}, InputError);
}

}  // namespace
}  // namespace lpv::lesson
