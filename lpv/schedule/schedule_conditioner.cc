#include "lpv/schedule/schedule_conditioner.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <utility>

#include "lpv/core/error.h"

namespace lpv {
namespace {

constexpr const char* kSource = "schedule conditioner options";

bool Fail(std::string* error, const std::string& field, const std::string& problem,
          const std::string& value) {
  if (error != nullptr) *error = InputErrorMessage(kSource, field, problem, value);
  return false;
}

// Positive and not NaN; +inf allowed when `allow_inf`.
bool IsPositive(double value, bool allow_inf) {
  return value > 0.0 && (allow_inf || std::isfinite(value));
}

}  // namespace

bool ConditionerOptions::IsValid(std::string* error) const {
  if (!IsPositive(dt, false)) return Fail(error, "dt", "must be finite and > 0", FormatNumber(dt));
  if (channels.empty()) return Fail(error, "channels", "at least one channel is required", "0");
  std::set<std::string> names;
  for (std::size_t j = 0; j < channels.size(); ++j) {
    const ConditionerChannel& c = channels[j];
    const std::string field = "channels[" + std::to_string(j) + "] ('" + c.name + "')";
    if (c.name.empty()) return Fail(error, field + ".name", "empty channel name", "''");
    if (!names.insert(c.name).second) {
      return Fail(error, field + ".name", "duplicate channel name", "'" + c.name + "'");
    }
    if (!std::isfinite(c.min)) return Fail(error, field + ".min", "must be finite", FormatNumber(c.min));
    if (!std::isfinite(c.max)) return Fail(error, field + ".max", "must be finite", FormatNumber(c.max));
    if (!(c.min < c.max)) {
      return Fail(error, field + ".max", "must be > min",
                  FormatNumber(c.max) + " <= " + FormatNumber(c.min));
    }
    if (!IsPositive(c.tau, false)) {
      return Fail(error, field + ".tau", "must be finite and > 0", FormatNumber(c.tau));
    }
    if (!IsPositive(c.rate_limit, true)) {
      return Fail(error, field + ".rate_limit", "must be > 0", FormatNumber(c.rate_limit));
    }
    if (!IsPositive(c.max_jump, true)) {
      return Fail(error, field + ".max_jump", "must be > 0", FormatNumber(c.max_jump));
    }
    if (!IsPositive(c.stale_after, true)) {
      return Fail(error, field + ".stale_after", "must be > 0", FormatNumber(c.stale_after));
    }
  }
  if (error != nullptr) error->clear();
  return true;
}

ScheduleConditioner::ScheduleConditioner(ConditionerOptions options)
    : options_(std::move(options)) {
  std::string error;
  if (!options_.IsValid(&error)) throw InputError(error);
  const std::size_t n = options_.channels.size();
  state_.assign(n, 0.0);
  rate_.assign(n, 0.0);
  last_valid_.assign(n, 0.0);
  last_valid_time_.assign(n, 0.0);
  flags_.assign(n, kConditionerOk);
  for (std::size_t j = 0; j < n; ++j) {
    const ConditionerChannel& c = options_.channels[j];
    state_[j] = 0.5 * (c.min + c.max);
    last_valid_[j] = state_[j];
  }
}

std::uint32_t ScheduleConditioner::Reset(const double* rho0, double t0) noexcept {
  std::uint32_t all = kConditionerOk;
  for (std::size_t j = 0; j < state_.size(); ++j) {
    const ConditionerChannel& c = options_.channels[j];
    double value = rho0[j];
    std::uint32_t flags = kConditionerOk;
    if (std::isnan(value)) {
      flags |= kRawNaN | kHoldingLastValid;
      value = 0.5 * (c.min + c.max);
    } else if (std::isinf(value)) {
      flags |= kRawInfinite | kHoldingLastValid;
      value = 0.5 * (c.min + c.max);
    } else if (value < c.min) {
      flags |= kEnvelopeClamped;
      value = c.min;
    } else if (value > c.max) {
      flags |= kEnvelopeClamped;
      value = c.max;
    }
    state_[j] = value;
    last_valid_[j] = value;
    last_valid_time_[j] = t0;
    rate_[j] = 0.0;
    flags_[j] = flags;
    all |= flags;
  }
  return all;
}

std::uint32_t ScheduleConditioner::Update(double t, const ScheduleMeasurement* raw,
                                          double* filtered, double* normalized) noexcept {
  const double dt = options_.dt;
  std::uint32_t all = kConditionerOk;
  for (std::size_t j = 0; j < state_.size(); ++j) {
    const ConditionerChannel& c = options_.channels[j];
    const double value = raw[j].value;
    std::uint32_t flags = kConditionerOk;
    if (std::isnan(value)) {
      flags |= kRawNaN;
    } else if (std::isinf(value)) {
      flags |= kRawInfinite;
    } else if (std::fabs(value - last_valid_[j]) > c.max_jump) {
      flags |= kRawJump;
    }
    // Written so that a NaN time or timestamp also counts as stale.
    if (!(t - raw[j].timestamp <= c.stale_after)) flags |= kRawStale;

    double input;
    if (flags == kConditionerOk) {
      input = value;
      last_valid_[j] = value;
      last_valid_time_[j] = raw[j].timestamp;
    } else {
      input = last_valid_[j];
      flags |= kHoldingLastValid;
    }

    // The lesson's update: rate = clamp((raw - rho_f) / tau, -nu, nu),
    // rho_f = clamp(rho_f + dt * rate, min, max).
    const double requested = (input - state_[j]) / c.tau;
    double rate = requested;
    if (requested > c.rate_limit) {
      rate = c.rate_limit;
      flags |= kRateLimited;
    } else if (requested < -c.rate_limit) {
      rate = -c.rate_limit;
      flags |= kRateLimited;
    }
    double next = state_[j] + dt * rate;
    if (next < c.min) {
      next = c.min;
      flags |= kEnvelopeClamped;
    } else if (next > c.max) {
      next = c.max;
      flags |= kEnvelopeClamped;
    }
    state_[j] = next;
    rate_[j] = rate;
    flags_[j] = flags;
    all |= flags;
    filtered[j] = next;
    if (normalized != nullptr) normalized[j] = (next - c.min) / (c.max - c.min);
  }
  return all;
}

}  // namespace lpv
