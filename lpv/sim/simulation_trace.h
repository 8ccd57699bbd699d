// Signals recorded by the sampled-data closed-loop simulator, one row per
// control sample k = 0..N at t_k = k dt.
#ifndef LPV_SIM_SIMULATION_TRACE_H_
#define LPV_SIM_SIMULATION_TRACE_H_

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace lpv {

/// Row-major matrix: one row per sample, one column per channel.
using TraceMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// Recorded closed-loop signals. Every matrix has samples() rows. Units are
/// those of the plant's and the table's signals; time in seconds.
struct SimulationTrace {
  Eigen::VectorXd time;        ///< t_k [s].
  TraceMatrix reference;       ///< r_k (p columns).
  TraceMatrix state;           ///< x(t_k), before the interval's integration (n columns).
  TraceMatrix tracking_error;  ///< e_k = r_k - x_tracked(t_k) (p columns).
  TraceMatrix control;         ///< applied (saturated) u_k, held over [t_k, t_{k+1}] (m columns).
  TraceMatrix control_unsaturated;  ///< u_k before the actuator limits (m columns).
  TraceMatrix schedule_raw;         ///< raw scheduling measurement (d columns).
  TraceMatrix schedule_filtered;    ///< conditioned value fed to the controller (d columns).
  /// Interpolated controller data, packed as GainTable::packed_node:
  /// K row-major (m*n) | Kr row-major (m*p) | x_trim (n) | u_trim (m).
  TraceMatrix gains;
  std::vector<std::uint32_t> controller_flags;   ///< ControllerFlag bits per sample.
  std::vector<std::uint32_t> conditioner_flags;  ///< ConditionerFlag bits per sample.

  std::size_t samples() const { return static_cast<std::size_t>(time.size()); }

  /// Sizes every member for `samples` rows (contents unspecified).
  void Resize(std::size_t samples, std::size_t n, std::size_t m, std::size_t p, std::size_t d,
              std::size_t gain_stride);
  /// Keeps the first `samples` rows (samples <= samples()).
  void Truncate(std::size_t samples);
};

}  // namespace lpv

#endif  // LPV_SIM_SIMULATION_TRACE_H_
