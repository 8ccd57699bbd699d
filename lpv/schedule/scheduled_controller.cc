#include "lpv/schedule/scheduled_controller.h"

#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include "lpv/core/error.h"

namespace lpv {
namespace {

constexpr const char* kSource = "scheduled controller";

}  // namespace

ScheduledController::ScheduledController(std::shared_ptr<const GainTable> table,
                                         ActuatorLimits limits)
    : table_(table ? std::move(table)
                   : throw InputError(InputErrorMessage(kSource, "table", "null gain table"))),
      interpolator_(table_->grid()),
      limits_(std::move(limits)) {
  const auto m = static_cast<Eigen::Index>(table_->n_inputs());
  constexpr double kInf = std::numeric_limits<double>::infinity();
  if (limits_.u_min.size() == 0 && limits_.u_max.size() == 0) {
    limits_.u_min = Eigen::VectorXd::Constant(m, -kInf);
    limits_.u_max = Eigen::VectorXd::Constant(m, kInf);
  }
  if (limits_.u_min.size() != m) {
    ThrowInputError(kSource, "limits.u_min", "must have one entry per input (" +
                                                 std::to_string(m) + ")",
                    std::to_string(limits_.u_min.size()) + " entries");
  }
  if (limits_.u_max.size() != m) {
    ThrowInputError(kSource, "limits.u_max", "must have one entry per input (" +
                                                 std::to_string(m) + ")",
                    std::to_string(limits_.u_max.size()) + " entries");
  }
  for (Eigen::Index i = 0; i < m; ++i) {
    const std::string index = "[" + std::to_string(i) + "]";
    const double lo = limits_.u_min[i];
    const double hi = limits_.u_max[i];
    if (std::isnan(lo) || lo == kInf) {
      ThrowInputError(kSource, "limits.u_min" + index, "must be a number < +inf",
                      FormatNumber(lo));
    }
    if (std::isnan(hi) || hi == -kInf) {
      ThrowInputError(kSource, "limits.u_max" + index, "must be a number > -inf",
                      FormatNumber(hi));
    }
    if (lo > hi) {
      ThrowInputError(kSource, "limits" + index, "u_min must be <= u_max",
                      FormatNumber(lo) + " > " + FormatNumber(hi));
    }
  }
  gains_.assign(table_->packed_stride(), 0.0);
  u_unsat_.assign(table_->n_inputs(), 0.0);
  u_last_.assign(table_->n_inputs(), 0.0);
}

std::uint32_t ScheduledController::Step(const double* rho, const double* x, const double* r,
                                        double* u) noexcept {
  const GainTable& table = *table_;
  const std::size_t n = table.n_states();
  const std::size_t m = table.n_inputs();
  const std::size_t p = table.n_references();
  std::uint32_t flags = kControllerOk;

  // 1. Schedule: clamp to the grid's box, find the cell, blend the corners.
  if (interpolator_.Locate(rho, &location_)) flags |= kScheduleClamped;
  interpolator_.Weights(location_, &corners_);
  const std::size_t stride = table.packed_stride();
  double* gains = gains_.data();
  {
    const double w = corners_.weight[0];
    const double* node = table.packed_node(corners_.index[0]);
    for (std::size_t k = 0; k < stride; ++k) gains[k] = w * node[k];
  }
  for (std::size_t c = 1; c < corners_.count; ++c) {
    const double w = corners_.weight[c];
    const double* node = table.packed_node(corners_.index[c]);
    for (std::size_t k = 0; k < stride; ++k) gains[k] += w * node[k];
  }
  const double* K = gains;
  const double* Kr = K + m * n;
  const double* x_trim = Kr + m * p;
  const double* u_trim = x_trim + n;

  // 2. Inputs must be finite; otherwise hold (see header).
  bool finite = true;
  for (std::size_t j = 0; j < n; ++j) finite = finite && std::isfinite(x[j]);
  for (std::size_t l = 0; l < p; ++l) finite = finite && std::isfinite(r[l]);

  // 3. The law u = u_trim - K (x - x_trim) + Kr r.
  if (finite) {
    for (std::size_t i = 0; i < m; ++i) {
      double feedback = 0.0;
      const double* k_row = K + i * n;
      for (std::size_t j = 0; j < n; ++j) feedback += k_row[j] * (x[j] - x_trim[j]);
      double feedforward = 0.0;
      const double* kr_row = Kr + i * p;
      for (std::size_t l = 0; l < p; ++l) feedforward += kr_row[l] * r[l];
      const double value = u_trim[i] - feedback + feedforward;
      finite = finite && std::isfinite(value);
      u_unsat_[i] = value;
    }
  }
  if (!finite) {
    // Hold: the last output, or before any output the scheduled trim input.
    flags |= kNonFiniteInput;
    for (std::size_t i = 0; i < m; ++i) u_unsat_[i] = has_output_ ? u_last_[i] : u_trim[i];
  }

  // 4. Actuator limits.
  for (std::size_t i = 0; i < m; ++i) {
    const double lo = limits_.u_min[static_cast<Eigen::Index>(i)];
    const double hi = limits_.u_max[static_cast<Eigen::Index>(i)];
    double value = u_unsat_[i];
    if (value < lo) {
      value = lo;
      flags |= kInputSaturated;
    } else if (value > hi) {
      value = hi;
      flags |= kInputSaturated;
    }
    u[i] = value;
    u_last_[i] = value;
  }
  has_output_ = true;
  return flags;
}

}  // namespace lpv
