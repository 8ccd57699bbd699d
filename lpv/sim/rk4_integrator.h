// Classical fourth-order Runge-Kutta with the input held over the interval.
#ifndef LPV_SIM_RK4_INTEGRATOR_H_
#define LPV_SIM_RK4_INTEGRATOR_H_

#include <string>
#include <vector>

#include "lpv/sim/integrator.h"

namespace lpv {

/// Options of Rk4Integrator.
struct Rk4Options {
  /// Equal RK4 steps per control interval (>= 1). The default, one step per
  /// interval, is exactly the lesson's rk4Step (§11).
  int substeps = 1;
  /// True when usable; otherwise writes the reason (naming the field and
  /// value) to *error when error != nullptr.
  bool IsValid(std::string* error) const;
};

/// Fixed-step classical RK4. With step s = h / substeps and t_i = t0 + i s
/// (formulas below written with h for s),
/// each substep is
///   k1 = f(t_i, x), k2 = f(t_i + h/2, x + (h/2) k1), k3 = f(t_i + h/2, x + (h/2) k2),
///   k4 = f(t_i + h, x + h k3),  x <- x + h (k1 + 2 k2 + 2 k3 + k4) / 6,
/// evaluated in this order (bit-compatible with the lesson's rk4Step).
class Rk4Integrator final : public Integrator {
 public:
  /// Throws InputError when !options.IsValid().
  explicit Rk4Integrator(Rk4Options options = {});

  const char* name() const noexcept override { return "rk4"; }
  void Initialize(const ContinuousPlant& plant) override;
  /// Returns kNotInitialized, kInvalidInterval, kNonFiniteState (x then holds
  /// the non-finite result) or kSuccess.
  IntegrationStatus Advance(double t0, double h, const double* u, const double* p,
                            double* x) noexcept override;
  IntegratorStats stats() const noexcept override { return stats_; }

  const Rk4Options& options() const { return options_; }

 private:
  Rk4Options options_;
  const ContinuousPlant* plant_ = nullptr;
  std::size_t n_ = 0;
  // Workspace, 5 blocks of n: k1, k2, k3, k4, stage state.
  std::vector<double> work_;
  IntegratorStats stats_;
};

}  // namespace lpv

#endif  // LPV_SIM_RK4_INTEGRATOR_H_
