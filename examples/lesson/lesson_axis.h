// The lesson's second-order axis (§4.1, §10, §11): an aircraft attitude
// channel or a robotic joint,
//   x1' = x2,
//   x2' = -a(rho) x2 - b(rho) x1 - 0.08 x1^3 + g(rho) u,
// with a(rho) = 0.8 + 0.7 rho, b(rho) = 1.4 - 0.5 rho, g(rho) = 1 / (1 + 0.8 rho),
// its reference command, raw scheduling signal and implementation constants.
// Time in seconds; x1 "position", x2 "rate", u the control, rho dimensionless.
#ifndef LPV_EXAMPLES_LESSON_LESSON_AXIS_H_
#define LPV_EXAMPLES_LESSON_LESSON_AXIS_H_

#include "lpv/model/signal.h"
#include "lpv/sim/continuous_plant.h"

namespace lpv::lesson {

/// Scenario constants of the lesson (§10, §11).
inline constexpr double kEnvelopeMin = 0.0;  ///< certified envelope of rho.
inline constexpr double kEnvelopeMax = 1.0;
inline constexpr double kScheduleTau = 0.25;       ///< schedule filter time constant [s].
inline constexpr double kScheduleRateLimit = 0.9;  ///< |d rho_f / dt| <= 0.9 [1/s].
inline constexpr double kControlLimit = 8.0;       ///< |u| <= 8.
inline constexpr double kDefaultDt = 0.002;        ///< control sample period [s].
inline constexpr double kDefaultDuration = 40.0;   ///< final time [s].
inline constexpr double kCubicCoefficient = 0.08;  ///< d_nl(x) = -0.08 x1^3.

/// Plant coefficients at rho.
struct PlantCoefficients {
  double a;  ///< damping, 0.8 + 0.7 rho.
  double b;  ///< stiffness, 1.4 - 0.5 rho.
  double g;  ///< input effectiveness, 1 / (1 + 0.8 rho).
};
/// Inline: evaluated in every right-hand side call of the plant.
inline PlantCoefficients LessonPlantCoefficients(double rho) {
  return {0.8 + 0.7 * rho, 1.4 - 0.5 * rho, 1.0 / (1.0 + 0.8 * rho)};
}

/// r(t) = 0.40 sin(0.30 t) + 0.20 [t >= 8].
double LessonReference(double t);

/// Raw schedule clamp(0.50 + 0.40 sin(0.12 t) + 0.08 sin(0.90 t), 0, 1).
double LessonRawSchedule(double t);

/// The axis as a ContinuousPlant: states (position, rate), input u, one
/// parameter rho (the raw schedule, held over each control interval).
class LessonAxisPlant final : public ContinuousPlant {
 public:
  LessonAxisPlant();
  const SignalList& states() const override { return states_; }
  const SignalList& inputs() const override { return inputs_; }
  const SignalList& parameters() const override { return parameters_; }
  /// x = (x1, x2), u = (u), p = (rho). Same arithmetic as the lesson's
  /// derivative().
  void Derivative(double t, const double* x, const double* u, const double* p,
                  double* xdot) const noexcept override;
  /// Exact Jacobian of Derivative (column-major 2 x 2):
  ///   [ 0                        1       ]
  ///   [ -b(rho) - 0.24 x1^2      -a(rho) ]
  /// Always provided (returns true).
  bool Jacobian(double t, const double* x, const double* u, const double* p,
                double* jacobian) const noexcept override;

 private:
  SignalList states_, inputs_, parameters_;
};

}  // namespace lpv::lesson

#endif  // LPV_EXAMPLES_LESSON_LESSON_AXIS_H_
