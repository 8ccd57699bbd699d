// Aggregate closed-loop metrics over sampled signals (§9.3): tracking error
// RMS and peak, peak control, saturation duration, and how long the
// scheduling path was not nominal (schedule clamped to the table's grid,
// conditioner rate limit or envelope clamp active, last valid value held).
#ifndef LPV_SIM_METRICS_H_
#define LPV_SIM_METRICS_H_

#include <cstddef>
#include <cstdint>

#include "lpv/sim/simulation_trace.h"

namespace lpv {

/// Metrics over samples k = 0..N (N + 1 samples). For several references the
/// error at a sample is the vector e_k; ||.|| is the Euclidean norm and
/// |.|_inf the largest absolute entry (for one reference both are |e_k|, the
/// lesson's definitions).
struct TrackingMetrics {
  /// e_RMS = sqrt( (1/(N+1)) sum_k ||e_k||^2 ), the lesson's sample mean
  /// (units of the tracked state).
  double rms_error = 0.0;
  double peak_error = 0.0;    ///< e_max = max_k |e_k|_inf.
  double peak_control = 0.0;  ///< u_max = max_k |u_k|_inf (applied control).
  /// Total time with the control at a limit [s]: dt times the number of
  /// saturated samples k < N (u_k is held over [t_k, t_k + dt]; the last
  /// sample opens no interval).
  double saturation_time = 0.0;
  /// Time the controller's schedule lay outside the gain table's grid and was
  /// clamped to it (ControllerFlag kScheduleClamped) [s], counted like
  /// saturation_time.
  double schedule_clamped_time = 0.0;
  /// Time the conditioner's rate limit was active on some channel
  /// (ConditionerFlag kRateLimited) [s], counted like saturation_time.
  double rate_limited_time = 0.0;
  /// Time the conditioned schedule was clamped to the certified envelope on
  /// some channel (kEnvelopeClamped) [s], counted like saturation_time.
  double envelope_clamped_time = 0.0;
  /// Time some channel held its last valid raw value because the
  /// measurement was invalid (kHoldingLastValid) [s], counted like
  /// saturation_time.
  double holding_time = 0.0;
  std::size_t samples = 0;  ///< N + 1.
};

/// Streaming accumulation (used inside the simulation loop; no allocation).
class MetricsAccumulator {
 public:
  /// Adds one sample: e (p values), u (m values), the sample's
  /// ControllerFlag bits (kInputSaturated, kScheduleClamped) and
  /// ConditionerFlag bits (OR over channels: kRateLimited, kEnvelopeClamped,
  /// kHoldingLastValid), and the length of the interval the sample's u is
  /// held over [s] (0 for the last sample, or for a sample whose interval
  /// was not completed).
  void Add(const double* e, std::size_t p, const double* u, std::size_t m,
           std::uint32_t controller_flags, std::uint32_t conditioner_flags,
           double hold_interval) noexcept;
  /// The metrics of the samples added so far (rms 0 when none).
  TrackingMetrics Result() const noexcept;

 private:
  double sum_squared_error_ = 0.0;
  TrackingMetrics metrics_;
};

/// Metrics of a trace recorded with sample period dt [s] (the times from the
/// controller_flags and conditioner_flags bits; the last row opens no
/// interval). Equal to what the simulator accumulates while running, also
/// for a run truncated by an integration failure.
TrackingMetrics ComputeMetrics(const SimulationTrace& trace, double dt);

}  // namespace lpv

#endif  // LPV_SIM_METRICS_H_
