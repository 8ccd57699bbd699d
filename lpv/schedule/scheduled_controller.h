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
  kNonFiniteInput = 1u << 2,    ///< x or r had a NaN/inf entry: u is held at the last output.
};

class ScheduledController {
 public:
  /// Throws InputError for a null table, limits of the wrong size, NaN
  /// limits, or u_min > u_max. Unlimited when `limits` is empty.
  explicit ScheduledController(std::shared_ptr<const GainTable> table, ActuatorLimits limits = {});

  /// One control update. rho: grid().dims() scheduling values (already
  /// conditioned); x: n states; r: p references; u: m outputs (written).
  /// Returns ControllerFlag bits. noexcept, no allocation.
  std::uint32_t Step(const double* rho, const double* x, const double* r, double* u) noexcept;

  /// Interpolated data of the last Step (packed as GainTable::packed_node):
  /// K row-major (m*n), Kr row-major (m*p), x_trim (n), u_trim (m).
  const double* last_gains() const { return gains_.data(); }
  /// Unsaturated control of the last Step (m values).
  const double* last_unsaturated() const { return u_unsat_.data(); }

  const GainTable& table() const { return *table_; }

 private:
  std::shared_ptr<const GainTable> table_;
  MultilinearInterpolator interpolator_;
  ActuatorLimits limits_;
  std::vector<double> gains_;
  std::vector<double> u_unsat_;
  std::vector<double> u_last_;
  CellLocation location_;
  CornerWeights corners_;
};

}  // namespace lpv

#endif  // LPV_SCHEDULE_SCHEDULED_CONTROLLER_H_
