#include "examples/lesson/lesson_axis.h"

#include <algorithm>
#include <cmath>

namespace lpv::lesson {

double LessonReference(double t) {
  const double step = t >= 8.0 ? 0.20 : 0.0;
  return 0.40 * std::sin(0.30 * t) + step;
}

double LessonRawSchedule(double t) {
  const double value = 0.50 + 0.40 * std::sin(0.12 * t) + 0.08 * std::sin(0.90 * t);
  return std::max(0.0, std::min(1.0, value));
}

LessonAxisPlant::LessonAxisPlant()
    : states_({{"position", ""}, {"rate", ""}}, "lesson axis states"),
      inputs_({{"u", ""}}, "lesson axis inputs"),
      parameters_({{"rho", "1"}}, "lesson axis parameters") {}

void LessonAxisPlant::Derivative(double /*t*/, const double* x, const double* u, const double* p,
                                 double* xdot) const noexcept {
  const PlantCoefficients c = LessonPlantCoefficients(p[0]);
  const double nonlinear = kCubicCoefficient * x[0] * x[0] * x[0];
  xdot[0] = x[1];
  xdot[1] = -c.a * x[1] - c.b * x[0] - nonlinear + c.g * u[0];
}

bool LessonAxisPlant::Jacobian(double /*t*/, const double* x, const double* /*u*/,
                               const double* p, double* jacobian) const noexcept {
  const PlantCoefficients c = LessonPlantCoefficients(p[0]);
  // Column-major: jacobian[i + 2 j] = d f_i / d x_j.
  jacobian[0] = 0.0;                                          // d x1' / d x1
  jacobian[1] = -c.b - 3.0 * kCubicCoefficient * x[0] * x[0];  // d x2' / d x1
  jacobian[2] = 1.0;                                          // d x1' / d x2
  jacobian[3] = -c.a;                                         // d x2' / d x2
  return true;
}

}  // namespace lpv::lesson
