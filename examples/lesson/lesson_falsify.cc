#include "examples/lesson/lesson_falsify.h"

#include <algorithm>

#include "lpv/analysis/closed_loop.h"
#include "lpv/core/error.h"
#include "examples/lesson/lesson_axis.h"
#include "examples/lesson/lesson_lpv.h"

namespace lpv::lesson {

NonlinearLoop LessonNonlinearLoop(std::shared_ptr<const GainTable> table) {
  const char* source = "lesson falsify: table";
  if (!table || table->grid().dims() != 1 || table->grid().axis(0).name != "rho" || table->n_states() != 2 ||
      table->n_inputs() != 1) {
    ThrowInputError(source, "grid", "a lesson table has one parameter 'rho', 2 states and 1 input");
  }
  for (std::size_t i = 0; i < table->grid().size(); ++i) {
    const GainNode& node = table->node(i);
    if (!node.x_trim.isZero(0.0) || !node.u_trim.isZero(0.0)) {
      ThrowInputError(source, "nodes[" + std::to_string(i) + "]", "trims must be zero (x = 0 is the equilibrium)");
    }
  }
  NonlinearLoop loop;
  loop.states = 2;
  loop.linearisation = LessonClosedLoop(*table);
  const MatrixFunctionPtr K = GainFunction(*table);
  const auto plant = std::make_shared<const LessonAxisPlant>();
  loop.rhs = [K, plant](const Eigen::VectorXd& rho, const double* x, double* xdot) {
    const Eigen::MatrixXd k = K->Evaluate(rho);
    const double u = std::clamp(-(k(0, 0) * x[0] + k(0, 1) * x[1]), -kControlLimit, kControlLimit);
    plant->Derivative(0.0, x, &u, rho.data(), xdot);
  };
  return loop;
}

}  // namespace lpv::lesson
