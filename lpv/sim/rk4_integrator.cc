#include "lpv/sim/rk4_integrator.h"

#include <cmath>

#include "lpv/core/error.h"

namespace lpv {

bool Rk4Options::IsValid(std::string* error) const {
  if (substeps < 1) {
    if (error != nullptr) {
      *error = InputErrorMessage("rk4 options", "substeps", "must be at least 1",
                                 std::to_string(substeps));
    }
    return false;
  }
  return true;
}

Rk4Integrator::Rk4Integrator(Rk4Options options) : options_(options) {
  std::string error;
  if (!options_.IsValid(&error)) throw InputError(error);
}

void Rk4Integrator::Initialize(const ContinuousPlant& plant) {
  if (plant.n_states() == 0) ThrowInputError("rk4 integrator", "plant", "has no states");
  plant_ = &plant;
  n_ = plant.n_states();
  work_.assign(5 * n_, 0.0);
  stats_ = IntegratorStats{};
}

IntegrationStatus Rk4Integrator::Advance(double t0, double interval, const double* u,
                                         const double* p, double* x) noexcept {
  if (plant_ == nullptr) return IntegrationStatus::kNotInitialized;
  if (!std::isfinite(t0) || !std::isfinite(interval) || !(interval > 0.0)) {
    ++stats_.failures;
    return IntegrationStatus::kInvalidInterval;
  }
  const std::size_t n = n_;
  double* k1 = work_.data();
  double* k2 = k1 + n;
  double* k3 = k2 + n;
  double* k4 = k3 + n;
  double* stage = k4 + n;
  const int substeps = options_.substeps;
  // One substep: h is exactly the interval (the lesson's dt).
  const double h = substeps == 1 ? interval : interval / substeps;
  const double half_h = 0.5 * h;
  for (int s = 0; s < substeps; ++s) {
    const double t = substeps == 1 ? t0 : t0 + s * h;
    plant_->Derivative(t, x, u, p, k1);
    for (std::size_t i = 0; i < n; ++i) stage[i] = x[i] + half_h * k1[i];
    plant_->Derivative(t + half_h, stage, u, p, k2);
    for (std::size_t i = 0; i < n; ++i) stage[i] = x[i] + half_h * k2[i];
    plant_->Derivative(t + half_h, stage, u, p, k3);
    for (std::size_t i = 0; i < n; ++i) stage[i] = x[i] + h * k3[i];
    plant_->Derivative(t + h, stage, u, p, k4);
    bool finite = true;
    for (std::size_t i = 0; i < n; ++i) {
      x[i] = x[i] + h * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]) / 6.0;
      finite = finite && std::isfinite(x[i]);
    }
    stats_.steps += 1;
    stats_.rhs_evaluations += 4;
    if (!finite) {
      ++stats_.failures;
      return IntegrationStatus::kNonFiniteState;
    }
  }
  ++stats_.intervals;
  return IntegrationStatus::kSuccess;
}

}  // namespace lpv
