#include "lpv/sim/metrics.h"

#include <algorithm>
#include <cmath>

#include "lpv/schedule/schedule_conditioner.h"
#include "lpv/schedule/scheduled_controller.h"

namespace lpv {

void MetricsAccumulator::Add(const double* e, std::size_t p, const double* u, std::size_t m,
                             std::uint32_t controller_flags, std::uint32_t conditioner_flags,
                             double hold_interval) noexcept {
  double squared = 0.0;
  for (std::size_t j = 0; j < p; ++j) {
    squared += e[j] * e[j];
    metrics_.peak_error = std::max(metrics_.peak_error, std::abs(e[j]));
  }
  sum_squared_error_ += squared;
  for (std::size_t i = 0; i < m; ++i) {
    metrics_.peak_control = std::max(metrics_.peak_control, std::abs(u[i]));
  }
  if ((controller_flags & kInputSaturated) != 0) metrics_.saturation_time += hold_interval;
  if ((controller_flags & kScheduleClamped) != 0) metrics_.schedule_clamped_time += hold_interval;
  if ((conditioner_flags & kRateLimited) != 0) metrics_.rate_limited_time += hold_interval;
  if ((conditioner_flags & kEnvelopeClamped) != 0) metrics_.envelope_clamped_time += hold_interval;
  if ((conditioner_flags & kHoldingLastValid) != 0) metrics_.holding_time += hold_interval;
  ++metrics_.samples;
}

TrackingMetrics MetricsAccumulator::Result() const noexcept {
  TrackingMetrics result = metrics_;
  result.rms_error = metrics_.samples == 0
                         ? 0.0
                         : std::sqrt(sum_squared_error_ / static_cast<double>(metrics_.samples));
  return result;
}

TrackingMetrics ComputeMetrics(const SimulationTrace& trace, double dt) {
  MetricsAccumulator accumulator;
  const std::size_t samples = trace.samples();
  const auto p = static_cast<std::size_t>(trace.tracking_error.cols());
  const auto m = static_cast<std::size_t>(trace.control.cols());
  for (std::size_t k = 0; k < samples; ++k) {
    const auto row = static_cast<Eigen::Index>(k);
    const double hold = k + 1 < samples ? dt : 0.0;
    accumulator.Add(trace.tracking_error.row(row).data(), p, trace.control.row(row).data(), m,
                    trace.controller_flags[k], trace.conditioner_flags[k], hold);
  }
  return accumulator.Result();
}

}  // namespace lpv
