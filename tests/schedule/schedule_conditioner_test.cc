#include "lpv/schedule/schedule_conditioner.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "lpv/core/error.h"

namespace lpv {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = 3.14159265358979323846;

// The lesson's settings (§11): envelope [0, 1], tau = 0.25 s, nu = 0.9 /s,
// dt = 0.002 s.
ConditionerOptions LessonOptions() {
  ConditionerOptions options;
  options.dt = 0.002;
  ConditionerChannel channel;
  channel.name = "rho";
  channel.min = 0.0;
  channel.max = 1.0;
  channel.tau = 0.25;
  channel.rate_limit = 0.9;
  options.channels.push_back(channel);
  return options;
}

// Feeds raw(k) (timestamp = t) for k = 1..steps after Reset(rho0, 0) and
// returns rho_f(0..steps).
std::vector<double> RunFilter(ScheduleConditioner& conditioner, double rho0, int steps,
                              const std::function<double(int)>& raw) {
  const double dt = conditioner.options().dt;
  conditioner.Reset(&rho0, 0.0);
  std::vector<double> out{conditioner.filtered(0)};
  for (int k = 1; k <= steps; ++k) {
    const double t = k * dt;
    const ScheduleMeasurement m{raw(k), t};
    double filtered;
    conditioner.Update(t, &m, &filtered);
    out.push_back(filtered);
  }
  return out;
}

TEST(ScheduleConditionerTest, RateNeverExceedsLimitForAdversarialSignals) {
  std::mt19937 engine(1);
  std::uniform_real_distribution<double> noise(-0.5, 1.5);
  std::vector<double> noise_samples(5001);
  for (double& v : noise_samples) v = noise(engine);
  const std::vector<std::function<double(int)>> signals{
      [](int) { return 1.0; },                                    // step up
      [](int k) { return k < 2000 ? 1.0 : 0.0; },                 // step up then down
      [](int k) { return (k / 150) % 2 == 0 ? 1.0 : 0.0; },       // 0.3 s square wave
      [](int k) { return (k % 2 == 0) ? 2.0 : -1.0; },            // Nyquist square wave
      [&](int k) { return noise_samples[static_cast<std::size_t>(k)]; }};  // noise
  for (const double tau : {0.25, 0.01}) {
    for (const double nu : {0.9, 5.0}) {
      ConditionerOptions options = LessonOptions();
      options.channels[0].tau = tau;
      options.channels[0].rate_limit = nu;
      ScheduleConditioner conditioner(options);
      for (std::size_t s = 0; s < signals.size(); ++s) {
        const std::vector<double> rho = RunFilter(conditioner, 0.0, 5000, signals[s]);
        double max_rate = 0.0;
        for (std::size_t k = 1; k < rho.size(); ++k) {
          max_rate = std::max(max_rate, std::fabs(rho[k] - rho[k - 1]) / options.dt);
        }
        // nu (1 + 1e-12): the difference of two stored values carries one
        // rounding of rho_f + dt*rate (<= 1.1e-16 absolute, /dt = 5.6e-14).
        EXPECT_LE(max_rate, nu * (1.0 + 1e-12)) << "tau " << tau << " nu " << nu << " signal " << s;
        // The demand |raw - rho_f| / tau exceeds nu at some sample for every
        // signal when nu = 0.9 or tau = 0.01 (steps of 1 demand >= 4), and for
        // the Nyquist wave of amplitude 3 (demand >= 8) in every case.
        if (nu < 1.0 || tau < 0.1 || s == 3) {
          EXPECT_GE(max_rate, nu * (1.0 - 1e-12)) << "the limit must be active: " << s;
        }
      }
    }
  }
}

TEST(ScheduleConditionerTest, SmallStepIsFirstOrderResponse) {
  const ConditionerOptions options = LessonOptions();
  ScheduleConditioner conditioner(options);
  const double tau = options.channels[0].tau, dt = options.dt, h = dt / tau;
  // Step 0.5 -> 0.625 (dyadic, exact): requested rate <= 0.125 / 0.25 = 0.5 < nu.
  const std::vector<double> rho = RunFilter(conditioner, 0.5, 2500, [](int) { return 0.625; });
  double max_continuous_error = 0.0;
  for (std::size_t k = 0; k < rho.size(); ++k) {
    const double response = (rho[k] - 0.5) / 0.125;
    const double discrete = 1.0 - std::pow(1.0 - h, static_cast<double>(k));
    // 1e-12: the recursion contracts by (1 - h) per step, so rounding stays
    // below ~eps / h = 1.4e-14 absolute, 1.1e-13 after dividing by 0.125.
    ASSERT_NEAR(response, discrete, 1e-12) << "k " << k;
    max_continuous_error =
        std::max(max_continuous_error, std::fabs(response - (1.0 - std::exp(-static_cast<double>(k) * h))));
  }
  EXPECT_EQ(conditioner.flags(0) & kRateLimited, 0u) << "the step must be unsaturated";
  // Forward Euler: (1-h)^k = exp(-kh (1 + h/2 + ...)), so the error is
  // x e^{-x} h/2 (1 + O(h)) <= h / (2e) (1 + h) with x = t / tau; the lower
  // bound shows the measured lag is the Euler one (not accidentally better).
  const double bound = h / (2.0 * std::exp(1.0));
  EXPECT_LE(max_continuous_error, bound * (1.0 + h));
  EXPECT_GE(max_continuous_error, bound * (1.0 - h));
}

TEST(ScheduleConditionerTest, SinusoidGainIsFirstOrderLowPass) {
  ConditionerOptions options = LessonOptions();
  ScheduleConditioner conditioner(options);
  const double tau = options.channels[0].tau, dt = options.dt, h = dt / tau;
  const int period = 800;  // samples: whole periods make the projection exact
  const double w = 2.0 * kPi / (period * dt);  // 3.93 rad/s, w tau = 0.98
  const double amplitude = 0.1;  // peak requested rate ~ A w / sqrt(2) = 0.28 < nu
  const int settle = 8 * period;   // 12.8 s = 51 tau: transient e^-51
  const int measure = 4 * period;
  const std::vector<double> rho = RunFilter(conditioner, 0.5, settle + measure, [&](int k) {
    return 0.5 + amplitude * std::sin(w * k * dt);
  });
  double a = 0.0, b = 0.0;
  for (int k = settle + 1; k <= settle + measure; ++k) {
    a += (rho[static_cast<std::size_t>(k)] - 0.5) * std::sin(w * k * dt);
    b += (rho[static_cast<std::size_t>(k)] - 0.5) * std::cos(w * k * dt);
  }
  const double gain = 2.0 * std::hypot(a, b) / measure / amplitude;
  // The Euler recursion rho_f(k) = (1-h) rho_f(k-1) + h rho(k) has
  // H(z) = h z / (z - (1 - h)).
  const double cw = std::cos(w * dt), sw = std::sin(w * dt);
  const double discrete_gain = h / std::hypot(1.0 - (1.0 - h) * cw, (1.0 - h) * sw);
  // 1e-9: the projection over whole periods is exact for the steady state;
  // what is left is the e^-51 transient and rounding.
  EXPECT_NEAR(gain, discrete_gain, 1e-9);
  // h = 0.008: the discrete gain differs from 1/sqrt(1 + (w tau)^2) by
  // O(dt/tau + w dt) (1.4e-3 here), below h.
  EXPECT_NEAR(gain, 1.0 / std::sqrt(1.0 + (w * tau) * (w * tau)), h);
}

TEST(ScheduleConditionerTest, SaturatedStepRampsAtExactlyNu) {
  const ConditionerOptions options = LessonOptions();
  ScheduleConditioner conditioner(options);
  const double nu = 0.9, tau = 0.25, dt = options.dt;
  double rho0 = 0.0;
  conditioner.Reset(&rho0, 0.0);
  double previous = 0.0;
  int ramp_steps = 0;
  for (int k = 1; k <= 1000; ++k) {
    const ScheduleMeasurement m{1.0, k * dt};
    double filtered;
    const std::uint32_t flags = conditioner.Update(k * dt, &m, &filtered);
    if ((1.0 - previous) / tau > nu) {
      EXPECT_EQ(conditioner.rate(0), nu) << "exactly the limit";
      EXPECT_NE(flags & kRateLimited, 0u);
      // 1e-15: one rounding of previous + dt * nu (values <= 1).
      EXPECT_NEAR(filtered - previous, dt * nu, 1e-15);
      ++ramp_steps;
    } else {
      EXPECT_EQ(flags & kRateLimited, 0u);
      EXPECT_LT(conditioner.rate(0), nu);
    }
    previous = filtered;
  }
  // The ramp ends where (1 - rho_f) / tau = nu: rho_f = 0.775 at t = 0.861 s.
  EXPECT_NEAR(ramp_steps, 0.775 / (nu * dt), 1.0);
}

TEST(ScheduleConditionerTest, ClampsToEnvelopeAndNormalises) {
  ConditionerOptions options = LessonOptions();
  options.channels[0].min = -2.0;
  options.channels[0].max = 6.0;
  options.channels[0].rate_limit = kInf;  // allowed: no rate limit
  ScheduleConditioner conditioner(options);
  double rho0 = 5.9;
  conditioner.Reset(&rho0, 0.0);
  bool clamped = false;
  for (int k = 1; k <= 2000; ++k) {
    const double t = k * options.dt;
    const ScheduleMeasurement m{k < 1000 ? 100.0 : -100.0, t};
    double filtered, eta;
    const std::uint32_t flags = conditioner.Update(t, &m, &filtered, &eta);
    EXPECT_GE(filtered, -2.0);
    EXPECT_LE(filtered, 6.0);
    EXPECT_EQ(eta, (filtered + 2.0) / 8.0);
    if (flags & kEnvelopeClamped) {
      clamped = true;
      EXPECT_TRUE(filtered == 6.0 || filtered == -2.0);
    }
  }
  EXPECT_TRUE(clamped);
  EXPECT_EQ(conditioner.filtered(0), -2.0) << "ends clamped at min";
  // Reset clamps the initial value and replaces NaN by the midpoint.
  rho0 = 50.0;
  conditioner.Reset(&rho0, 0.0);
  EXPECT_EQ(conditioner.filtered(0), 6.0);
  rho0 = kNaN;
  conditioner.Reset(&rho0, 0.0);
  EXPECT_EQ(conditioner.filtered(0), 2.0);
}

// Reset never changes rho0 silently: a clamped or replaced initial value is
// flagged per channel (and in the return value) until the next Update.
TEST(ScheduleConditionerTest, ResetFlagsClampedAndNonFiniteInitialValues) {
  ConditionerOptions options = LessonOptions();
  ConditionerChannel second = options.channels[0];
  second.name = "speed";
  second.min = 10.0;
  second.max = 50.0;
  options.channels.push_back(second);
  ScheduleConditioner conditioner(options);
  struct Case {
    double rho0;
    double expected_state;
    std::uint32_t expected_flags;
  };
  // Channel 0 runs through every case while channel 1 stays valid at 30.
  const std::vector<Case> cases{
      {0.25, 0.25, kConditionerOk},
      {0.0, 0.0, kConditionerOk},  // the bounds themselves are inside
      {1.0, 1.0, kConditionerOk},
      {1.7, 1.0, kEnvelopeClamped},
      {-0.2, 0.0, kEnvelopeClamped},
      {kNaN, 0.5, kRawNaN | kHoldingLastValid},
      {kInf, 0.5, kRawInfinite | kHoldingLastValid},
      {-kInf, 0.5, kRawInfinite | kHoldingLastValid},
  };
  for (const Case& c : cases) {
    const double rho0[2] = {c.rho0, 30.0};
    const std::uint32_t all = conditioner.Reset(rho0, 1.5);
    EXPECT_EQ(conditioner.flags(0), c.expected_flags) << "rho0 = " << c.rho0;
    EXPECT_EQ(conditioner.flags(1), kConditionerOk) << "rho0 = " << c.rho0;
    EXPECT_EQ(all, c.expected_flags) << "rho0 = " << c.rho0;
    EXPECT_EQ(conditioner.filtered(0), c.expected_state) << "rho0 = " << c.rho0;
    EXPECT_EQ(conditioner.filtered(1), 30.0);
    EXPECT_EQ(conditioner.rate(0), 0.0);
    EXPECT_EQ(conditioner.last_valid_time(0), 1.5);
  }
  // Both channels bad: the return value ORs them, flags stay per channel.
  const double both[2] = {kNaN, 99.0};
  EXPECT_EQ(conditioner.Reset(both, 0.0), kRawNaN | kHoldingLastValid | kEnvelopeClamped);
  EXPECT_EQ(conditioner.flags(0), kRawNaN | kHoldingLastValid);
  EXPECT_EQ(conditioner.flags(1), kEnvelopeClamped);
  EXPECT_EQ(conditioner.filtered(1), 50.0);
  // The next valid Update replaces the Reset flags with its own.
  const ScheduleMeasurement raw[2] = {{0.5, 0.002}, {50.0, 0.002}};
  double filtered[2];
  EXPECT_EQ(conditioner.Update(0.002, raw, filtered), kConditionerOk);
  EXPECT_EQ(conditioner.flags(0), kConditionerOk);
  EXPECT_EQ(conditioner.flags(1), kConditionerOk);
}

// A fault scenario: raw steps 0.3 -> 0.6 at k = 1, faults for k in
// [100, 300), then valid raw value 0.7 from k = 300. While faulted the filter
// must follow exactly what a conditioner fed 0.6 would do.
void ExpectFaultHeld(const std::function<ScheduleMeasurement(double t)>& faulty,
                     std::uint32_t fault_flag, ConditionerOptions options) {
  ScheduleConditioner conditioner(options);
  ScheduleConditioner reference(options);
  const double rho0 = 0.3;
  conditioner.Reset(&rho0, 0.0);
  reference.Reset(&rho0, 0.0);
  for (int k = 1; k <= 1500; ++k) {
    const double t = k * options.dt;
    const bool in_fault = k >= 100 && k < 300;
    const double valid = k < 300 ? 0.6 : 0.7;
    const ScheduleMeasurement m = in_fault ? faulty(t) : ScheduleMeasurement{valid, t};
    const ScheduleMeasurement good{valid, t};
    double filtered, expected;
    const std::uint32_t flags = conditioner.Update(t, &m, &filtered);
    reference.Update(t, &good, &expected);
    ASSERT_TRUE(std::isfinite(filtered));
    EXPECT_EQ(filtered, expected) << "k " << k;
    if (in_fault) {
      EXPECT_NE(flags & fault_flag, 0u) << "k " << k;
      EXPECT_NE(flags & kHoldingLastValid, 0u) << "k " << k;
      EXPECT_EQ(conditioner.last_valid_time(0), 99 * options.dt);
    } else {
      EXPECT_EQ(flags & (kRawNaN | kRawInfinite | kRawStale | kRawJump | kHoldingLastValid), 0u)
          << "k " << k;
    }
  }
  // 1e-5: after 1200 samples (9.6 tau) of recovery the residual of the
  // unsaturated 0.1 step is about 0.1 e^-9.6 = 7e-6.
  EXPECT_NEAR(conditioner.filtered(0), 0.7, 1e-5);
}

TEST(ScheduleConditionerTest, NaNIsHeld) {
  ExpectFaultHeld([](double t) { return ScheduleMeasurement{kNaN, t}; }, kRawNaN,
                  LessonOptions());
}

TEST(ScheduleConditionerTest, InfinityIsHeld) {
  ExpectFaultHeld([](double t) { return ScheduleMeasurement{kInf, t}; }, kRawInfinite,
                  LessonOptions());
  ExpectFaultHeld([](double t) { return ScheduleMeasurement{-kInf, t}; }, kRawInfinite,
                  LessonOptions());
}

TEST(ScheduleConditionerTest, StaleIsHeld) {
  ConditionerOptions options = LessonOptions();
  options.channels[0].stale_after = 0.01;  // 5 samples
  // A frozen measurement (timestamp 0.2 s, value 0.95) ages past stale_after.
  ScheduleConditioner conditioner(options);
  const double rho0 = 0.3;
  conditioner.Reset(&rho0, 0.0);
  const ScheduleMeasurement frozen{0.95, 0.2};
  double filtered;
  EXPECT_EQ(conditioner.Update(0.21, &frozen, &filtered) & kRawStale, 0u) << "age 0.01: not stale";
  EXPECT_NE(conditioner.Update(0.2100001, &frozen, &filtered) & kRawStale, 0u);
  const ScheduleMeasurement no_time{0.5, kNaN};
  EXPECT_NE(conditioner.Update(0.22, &no_time, &filtered) & kRawStale, 0u)
      << "a NaN timestamp is stale";
  // Full scenario: stale samples carry a nearby but old value.
  ExpectFaultHeld([](double t) { return ScheduleMeasurement{0.9, t - 0.02}; }, kRawStale,
                  options);
}

TEST(ScheduleConditionerTest, ImpossibleJumpIsHeld) {
  ConditionerOptions options = LessonOptions();
  options.channels[0].max_jump = 0.35;  // the 0.3 -> 0.6 step is possible, 0.6 -> 0.98 is not
  ExpectFaultHeld([](double t) { return ScheduleMeasurement{0.98, t}; }, kRawJump, options);
}

// The lesson's raw schedule (§11) and its filter loop, written as there.
double LessonRawSchedule(double t) {
  const double value = 0.50 + 0.40 * std::sin(0.12 * t) + 0.08 * std::sin(0.90 * t);
  return std::max(0.0, std::min(1.0, value));
}

TEST(ScheduleConditionerTest, ReproducesLessonFilterBitForBit) {
  constexpr double dt = 0.002, final_time = 40.0, tau = 0.25, rate_limit = 0.90;
  ScheduleConditioner conditioner(LessonOptions());
  double rho_filtered = LessonRawSchedule(0.0);
  conditioner.Reset(&rho_filtered, 0.0);
  const int steps = static_cast<int>(std::llround(final_time / dt));
  int limited = 0;
  for (int index = 0; index <= steps; ++index) {
    const double t = index * dt;
    const double rho_raw = LessonRawSchedule(t);
    const double requested = (rho_raw - rho_filtered) / tau;
    const double rho_dot = std::max(-rate_limit, std::min(rate_limit, requested));
    rho_filtered = std::max(0.0, std::min(1.0, rho_filtered + dt * rho_dot));

    const ScheduleMeasurement m{rho_raw, t};
    double filtered, eta;
    const std::uint32_t flags = conditioner.Update(t, &m, &filtered, &eta);
    ASSERT_EQ(filtered, rho_filtered) << "index " << index;  // bit-identical
    ASSERT_EQ(eta, rho_filtered) << "envelope [0, 1]: eta = rho_f";
    ASSERT_EQ(conditioner.rate(0), rho_dot);
    ASSERT_EQ(flags & ~(kRateLimited | kEnvelopeClamped), 0u);
    limited += (flags & kRateLimited) ? 1 : 0;
  }
  EXPECT_EQ(limited, 0) << "the lesson's schedule stays below nu (|rho'| <= 0.12)";
}

TEST(ScheduleConditionerTest, InvalidOptionsAreRejected) {
  struct Case {
    std::function<void(ConditionerOptions&)> edit;
    std::vector<std::string> expected;
  };
  const std::vector<Case> cases{
      {[](ConditionerOptions& o) { o.dt = 0.0; }, {"dt", "got 0"}},
      {[](ConditionerOptions& o) { o.dt = kNaN; }, {"dt", "NaN"}},
      {[](ConditionerOptions& o) { o.channels.clear(); }, {"channels", "at least one"}},
      {[](ConditionerOptions& o) { o.channels[0].name = ""; }, {"channels[0]", ".name", "empty"}},
      {[](ConditionerOptions& o) { o.channels.push_back(o.channels[0]); },
       {"channels[1] ('rho').name", "duplicate"}},
      {[](ConditionerOptions& o) { o.channels[0].min = kNaN; }, {"('rho').min", "NaN"}},
      {[](ConditionerOptions& o) { o.channels[0].max = kInf; }, {"('rho').max", "inf"}},
      {[](ConditionerOptions& o) { o.channels[0].max = 0.0; }, {"('rho').max", "0 <= 0"}},
      {[](ConditionerOptions& o) { o.channels[0].tau = -0.5; }, {"('rho').tau", "-0.5"}},
      {[](ConditionerOptions& o) { o.channels[0].tau = kInf; }, {"('rho').tau", "inf"}},
      {[](ConditionerOptions& o) { o.channels[0].rate_limit = 0.0; },
       {"('rho').rate_limit", "got 0"}},
      {[](ConditionerOptions& o) { o.channels[0].rate_limit = kNaN; },
       {"('rho').rate_limit", "NaN"}},
      {[](ConditionerOptions& o) { o.channels[0].max_jump = -1.0; },
       {"('rho').max_jump", "-1"}},
      {[](ConditionerOptions& o) { o.channels[0].stale_after = kNaN; },
       {"('rho').stale_after", "NaN"}},
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    ConditionerOptions options = LessonOptions();
    cases[i].edit(options);
    std::string error;
    EXPECT_FALSE(options.IsValid(&error)) << "case " << i;
    EXPECT_FALSE(options.IsValid(nullptr)) << "case " << i;
    for (const std::string& part : cases[i].expected) {
      EXPECT_THAT(error, HasSubstr(part)) << "case " << i;
    }
    EXPECT_THROW(ScheduleConditioner{options}, InputError) << "case " << i;
  }
  std::string error = "stale";
  EXPECT_TRUE(LessonOptions().IsValid(&error));
  EXPECT_EQ(error, "");
}

}  // namespace
}  // namespace lpv
