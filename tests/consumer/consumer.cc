// Downstream use of an installed lpv: builds a two-node gain table and
// evaluates the scheduled law halfway between the nodes. Exits 0 only when the
// interpolated control equals the hand-computed value, and the installed
// lesson runs alike directly and through the registered-plant interface.
#include <cmath>
#include <iostream>
#include <memory>
#include <vector>

#include "lpv/schedule/gain_table.h"
#include "lpv/schedule/scheduled_controller.h"
#include "lpv/sim/rk4_integrator.h"
#include "lpv/plant/registered_plant.h"
#include "examples/lesson/lesson_reference.h"
#include "examples/lesson/lesson_registration.h"
#include "examples/lesson/lesson_scenario.h"

int main() {
  lpv::RectilinearGrid grid({{"rho", "1", {0.0, 1.0}}});
  std::vector<lpv::GainNode> nodes(2);
  for (int i = 0; i < 2; ++i) {
    nodes[i].K = Eigen::MatrixXd::Constant(1, 2, 1.0 + i);   // K = [1 1] then [2 2]
    nodes[i].Kr = Eigen::MatrixXd::Constant(1, 1, 3.0);
    nodes[i].x_trim = Eigen::VectorXd::Zero(2);
    nodes[i].u_trim = Eigen::VectorXd::Zero(1);
  }
  auto table = std::make_shared<const lpv::GainTable>(
      "consumer", 1, grid, lpv::SignalList(std::vector<lpv::Signal>{{"x1", "m"}, {"x2", "m/s"}}),
      lpv::SignalList(std::vector<lpv::Signal>{{"u", "N"}}),
      lpv::SignalList(std::vector<lpv::Signal>{{"r", "m"}}), nodes);
  lpv::ScheduledController controller(table);
  const double rho = 0.5, x[2] = {1.0, 2.0}, r = 1.0;
  double u = 0.0;
  controller.Step(&rho, x, &r, &u);
  const double expected = -1.5 * (1.0 + 2.0) + 3.0 * 1.0;  // K(0.5) = [1.5 1.5]
  std::cout << "u = " << u << " (expected " << expected << ")\n";
  if (std::abs(u - expected) >= 1e-12) return 1;

  // The installed built-in lesson scenario runs and agrees with the installed
  // transcription of the lesson's own algorithm (same arithmetic: 1e-9).
  lpv::lesson::LessonScenarioOptions options;
  options.duration = 5.0;
  options.record = false;
  lpv::Rk4Integrator rk4;
  const lpv::SimulationResult run = lpv::lesson::RunLessonScenario(options, rk4);
  const lpv::lesson::ReferenceMetrics reference =
      lpv::lesson::RunLessonReference(options.nodes, options.dt, options.duration);
  std::cout << "lesson 5 s: rms " << run.metrics.rms_error << " (reference " << reference.rms_error
            << ")\n";
  if (std::abs(run.metrics.rms_error - reference.rms_error) >= 1e-9) return 1;

  // The same run through the registered-plant interface (the plant a
  // downstream program registers and looks up by name).
  lpv::lesson::RegisterLesson();
  const lpv::RegisteredPlant* plant = lpv::FindPlant("lesson");
  if (plant == nullptr) return 1;
  lpv::PlantSimulationRequest request;
  request.duration = 5.0;
  lpv::Rk4Integrator rk4_again;
  const lpv::PlantSimulation through = plant->simulate(request, rk4_again);
  std::cout << "lesson 5 s through the plant interface: rms " << through.result.metrics.rms_error << "\n";
  return through.result.metrics.rms_error == run.metrics.rms_error ? 0 : 1;
}
