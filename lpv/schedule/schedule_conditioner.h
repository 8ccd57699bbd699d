// Conditioning of raw scheduling measurements (§3, §7.1, §7.4):
// validate (NaN, infinite, stale, impossible jump) -> first-order filter with a
// symmetric rate limit  d(rho_f)/dt = sat_[-nu, nu]((rho - rho_f) / tau)
// (forward Euler at the sample period dt, exactly the lesson's update) ->
// clamp to the certified envelope [min, max] -> normalise
// eta = (rho_f - min) / (max - min).
//
// Fault behaviour: an invalid sample is never passed on; the filter is fed
// the last valid raw value instead (hold last valid) and the fault is
// flagged. Update() allocates nothing and throws nothing.
#ifndef LPV_SCHEDULE_SCHEDULE_CONDITIONER_H_
#define LPV_SCHEDULE_SCHEDULE_CONDITIONER_H_

#include <cstdint>
#include <string>
#include <vector>

namespace lpv {

/// Settings for one scheduling channel (units: those of rho; seconds).
struct ConditionerChannel {
  std::string name;
  double min = 0.0;            ///< Certified envelope lower bound.
  double max = 1.0;            ///< Certified envelope upper bound (> min).
  double tau = 0.25;           ///< Filter time constant [s], > 0.
  double rate_limit = 1.0;     ///< nu: |d rho_f / dt| <= nu [units/s], > 0 (inf allowed).
  /// A raw change larger than this between consecutive valid samples is an
  /// impossible jump [units per sample]; inf disables the check.
  double max_jump = 1e300;
  /// A measurement older than this [s] is stale; inf disables the check.
  double stale_after = 1e300;
};

struct ConditionerOptions {
  double dt = 0.002;  ///< Sample period [s], > 0.
  std::vector<ConditionerChannel> channels;
  /// True when the options are usable; otherwise writes the reason to *error
  /// (naming the channel, field and value).
  bool IsValid(std::string* error) const;
};

/// Health flags per channel (bit flags; several may be set in one update).
enum ConditionerFlag : std::uint32_t {
  kConditionerOk = 0,
  kRawNaN = 1u << 0,          ///< raw value NaN: held.
  kRawInfinite = 1u << 1,     ///< raw value +-inf: held.
  kRawStale = 1u << 2,        ///< measurement older than stale_after: held.
  kRawJump = 1u << 3,         ///< impossible jump: held.
  kRateLimited = 1u << 4,     ///< the rate limit was active this sample.
  kEnvelopeClamped = 1u << 5, ///< filtered value clamped to [min, max].
  kHoldingLastValid = 1u << 6 ///< the filter was fed the last valid value.
};

/// One raw measurement: value and the time it was taken [s].
struct ScheduleMeasurement {
  double value;
  double timestamp;
};

class ScheduleConditioner {
 public:
  /// Throws InputError when !options.IsValid() (the message is IsValid's).
  /// The filter starts at each envelope's midpoint (flags kConditionerOk)
  /// until Reset().
  explicit ScheduleConditioner(ConditionerOptions options);

  std::size_t channels() const { return options_.channels.size(); }
  const ConditionerOptions& options() const { return options_; }

  /// Initialises the filter state at `rho0` as the last valid raw value at
  /// time t0 (rho0: channels() values; t0 [s]) and sets the rate to 0.
  /// Nothing is changed silently; flags(j) reports what Reset did to rho0[j]
  /// until the next Update():
  ///   - inside [min, max]: kConditionerOk, the state is rho0[j];
  ///   - finite but outside: the state is clamped to the nearer bound and
  ///     kEnvelopeClamped is set;
  ///   - NaN (kRawNaN) or +-inf (kRawInfinite): the state is the envelope
  ///     midpoint (min + max) / 2, which also becomes the last valid value,
  ///     and kHoldingLastValid is set.
  /// Returns the OR of all channels' flags. noexcept, no allocation.
  std::uint32_t Reset(const double* rho0, double t0) noexcept;

  /// One sample at time t: validates raw[j], updates rho_f, writes the
  /// conditioned values to filtered[j] (always finite, inside the envelope)
  /// and, if normalized != nullptr, eta_j. Returns the OR of all channels'
  /// flags; per-channel flags via flags(j). noexcept, no allocation.
  ///
  /// A sample is valid when its value is finite, t - timestamp <= stale_after
  /// (a NaN time counts as stale) and |value - last valid| <= max_jump. An
  /// invalid sample feeds the last valid value to the filter. Because the
  /// jump test compares with the last *valid* value, a genuine persistent
  /// jump keeps the channel held until the raw value comes back within
  /// max_jump: the supervisor decides the fallback (e.g. from
  /// last_valid_time()).
  std::uint32_t Update(double t, const ScheduleMeasurement* raw, double* filtered,
                       double* normalized = nullptr) noexcept;

  std::uint32_t flags(std::size_t j) const { return flags_[j]; }
  double filtered(std::size_t j) const { return state_[j]; }
  /// The filter's rate this sample (after the limit, before the envelope
  /// clamp) [units/s].
  double rate(std::size_t j) const { return rate_[j]; }
  /// Timestamp of the last valid sample of channel j (t0 after Reset) [s].
  double last_valid_time(std::size_t j) const { return last_valid_time_[j]; }

 private:
  ConditionerOptions options_;
  std::vector<double> state_;
  std::vector<double> rate_;
  std::vector<double> last_valid_;
  std::vector<double> last_valid_time_;
  std::vector<std::uint32_t> flags_;
};

}  // namespace lpv

#endif  // LPV_SCHEDULE_SCHEDULE_CONDITIONER_H_
