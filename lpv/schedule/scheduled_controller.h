// The real-time scheduled state-feedback law (§4, §7.1):
//   u = clamp(u_trim(rho) - K(rho) (x - x_trim(rho)) + K_r(rho) r, u_min, u_max)
// with K, K_r, x_trim, u_trim interpolated multilinearly from a GainTable.
//
// Step() allocates nothing, throws nothing and runs in bounded time: every
// buffer is sized in the constructor. One controller instance per control
// loop (not thread-safe); the table it shares is immutable.
#ifndef LPV_SCHEDULE_SCHEDULED_CONTROLLER_H_
#define LPV_SCHEDULE_SCHEDULED_CONTROLLER_H_

#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "lpv/schedule/gain_table.h"
#include "lpv/model/interpolation.h"

namespace lpv {

/// Actuator position limits, one pair per input (same units as the input).
struct ActuatorLimits {
  Eigen::VectorXd u_min;  ///< m lower limits (may be -inf).
  Eigen::VectorXd u_max;  ///< m upper limits (may be +inf), u_min <= u_max.
};

/// Health of one controller step (bit flags).
enum ControllerFlag : std::uint32_t {
  kControllerOk = 0,
  kScheduleClamped = 1u << 0,   ///< rho outside the table's grid: clamped to its box.
  kInputSaturated = 1u << 1,    ///< at least one u_i hit a position limit.
  /// x or r had a NaN/inf entry (or the law overflowed): u is held at the
  /// last output; before the first output, at the scheduled trim u_trim(rho)
  /// clamped to the limits.
  kNonFiniteInput = 1u << 2,
};

class ScheduledController {
 public:
  /// Throws InputError for a null table, limits of the wrong size, NaN
  /// limits, u_min = +inf, u_max = -inf, or u_min > u_max. Unlimited when
  /// both vectors of `limits` are empty.
  explicit ScheduledController(std::shared_ptr<const GainTable> table, ActuatorLimits limits = {});

  /// One control update. rho: grid().dims() scheduling values (already
  /// conditioned); x: n states; r: p references; u: m outputs (written).
  /// Returns ControllerFlag bits. noexcept, no allocation.
  ///
  /// The gains are always interpolated at rho (a NaN coordinate is taken as
  /// the axis' lowest breakpoint, kScheduleClamped). When x or r is not
  /// finite, u is the last output (or, before any output, u_trim(rho)
  /// clamped to the limits) and kNonFiniteInput is set.
  std::uint32_t Step(const double* rho, const double* x, const double* r, double* u) noexcept;

  /// Interpolated data of the last Step (packed as GainTable::packed_node):
  /// K row-major (m*n), Kr row-major (m*p), x_trim (n), u_trim (m).
  const double* last_gains() const { return gains_.data(); }
  /// Unsaturated control of the last Step (m values); on a kNonFiniteInput
  /// step, the held value.
  const double* last_unsaturated() const { return u_unsat_.data(); }

  const GainTable& table() const { return *table_; }

 private:
  std::shared_ptr<const GainTable> table_;
  MultilinearInterpolator interpolator_;
  ActuatorLimits limits_;
  std::vector<double> gains_;
  std::vector<double> u_unsat_;
  std::vector<double> u_last_;
  bool has_output_ = false;  ///< false until the first Step.
  CellLocation location_;
  CornerWeights corners_;
};

}  // namespace lpv

#endif  // LPV_SCHEDULE_SCHEDULED_CONTROLLER_H_
