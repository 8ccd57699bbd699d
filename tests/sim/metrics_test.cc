// Tests of the aggregate metrics (§9.3) over sampled signals.
#include "lpv/sim/metrics.h"

#include <gtest/gtest.h>

#include <cmath>

#include "lpv/schedule/schedule_conditioner.h"
#include "lpv/schedule/scheduled_controller.h"

namespace lpv {
namespace {

TEST(MetricsTest, SampleMeanRmsPeaksAndSaturation) {
  MetricsAccumulator metrics;
  const double e[3] = {0.3, -0.4, 0.1};
  const double u[3] = {-2.0, 8.0, 1.0};
  metrics.Add(&e[0], 1, &u[0], 1, kControllerOk, kConditionerOk, 0.1);
  metrics.Add(&e[1], 1, &u[1], 1, kInputSaturated, kConditionerOk, 0.1);
  metrics.Add(&e[2], 1, &u[2], 1, kInputSaturated, kConditionerOk, 0.0);  // last: no interval
  const TrackingMetrics m = metrics.Result();
  EXPECT_EQ(m.samples, 3u);
  // sqrt((0.09 + 0.16 + 0.01) / 3): a few roundings, 1e-15.
  EXPECT_NEAR(m.rms_error, std::sqrt(0.26 / 3.0), 1e-15);
  EXPECT_EQ(m.peak_error, 0.4);
  EXPECT_EQ(m.peak_control, 8.0);
  EXPECT_EQ(m.saturation_time, 0.1);
  EXPECT_EQ(m.schedule_clamped_time, 0.0);
  EXPECT_EQ(m.rate_limited_time, 0.0);
}

TEST(MetricsTest, ScheduleClampAndConditionerFlagTimes) {
  // Each time is dt times the samples k < N with its flag, as saturation.
  MetricsAccumulator metrics;
  const double e = 0.0, u = 0.0;
  // k = 0: schedule clamped + rate limited; k = 1: envelope clamped + holding
  // (several channels' flags ORed) + saturated; k = 2: rate limited; k = 3:
  // every flag, but the last sample opens no interval.
  metrics.Add(&e, 1, &u, 1, kScheduleClamped, kRateLimited, 0.25);
  metrics.Add(&e, 1, &u, 1, kInputSaturated, kEnvelopeClamped | kHoldingLastValid | kRawNaN, 0.25);
  metrics.Add(&e, 1, &u, 1, kControllerOk, kRateLimited, 0.25);
  metrics.Add(&e, 1, &u, 1, kScheduleClamped | kInputSaturated,
              kRateLimited | kEnvelopeClamped | kHoldingLastValid, 0.0);
  const TrackingMetrics m = metrics.Result();
  EXPECT_EQ(m.schedule_clamped_time, 0.25);
  EXPECT_EQ(m.rate_limited_time, 0.5);
  EXPECT_EQ(m.envelope_clamped_time, 0.25);
  EXPECT_EQ(m.holding_time, 0.25);
  EXPECT_EQ(m.saturation_time, 0.25);
}

TEST(MetricsTest, VectorSignalsUseEuclideanRmsAndMaxAbsPeaks) {
  MetricsAccumulator metrics;
  const double e[2] = {3.0, -4.0};
  const double u[2] = {-1.5, 0.5};
  metrics.Add(e, 2, u, 2, kControllerOk, kConditionerOk, 0.01);
  const TrackingMetrics m = metrics.Result();
  EXPECT_EQ(m.rms_error, 5.0);  // sqrt(9 + 16), exact
  EXPECT_EQ(m.peak_error, 4.0);
  EXPECT_EQ(m.peak_control, 1.5);
  EXPECT_EQ(MetricsAccumulator{}.Result().rms_error, 0.0);
}

TEST(MetricsTest, ComputeMetricsOfATrace) {
  SimulationTrace trace;
  trace.Resize(4, 1, 1, 1, 1, 3);
  for (int k = 0; k < 4; ++k) {
    trace.time(k) = 0.5 * k;
    trace.tracking_error(k, 0) = k - 1.5;  // -1.5, -0.5, 0.5, 1.5
    trace.control(k, 0) = 2.0 * k;
    trace.controller_flags[k] = (k % 2 == 1) ? kInputSaturated : kScheduleClamped;
    trace.conditioner_flags[k] = k < 2 ? kRateLimited : kHoldingLastValid;
  }
  const TrackingMetrics m = ComputeMetrics(trace, 0.5);
  EXPECT_NEAR(m.rms_error, std::sqrt(5.0 / 4.0), 1e-15);  // (2.25 + 0.25 + 0.25 + 2.25) / 4
  EXPECT_EQ(m.peak_error, 1.5);
  EXPECT_EQ(m.peak_control, 6.0);
  EXPECT_EQ(m.saturation_time, 0.5);  // k = 1 counts; k = 3 is the last sample
  EXPECT_EQ(m.schedule_clamped_time, 1.0);  // k = 0, 2
  EXPECT_EQ(m.rate_limited_time, 1.0);      // k = 0, 1
  EXPECT_EQ(m.holding_time, 0.5);           // k = 2 (k = 3 is the last sample)
  EXPECT_EQ(m.envelope_clamped_time, 0.0);
  trace.Truncate(2);
  EXPECT_EQ(trace.samples(), 2u);
  EXPECT_EQ(ComputeMetrics(trace, 0.5).peak_control, 2.0);
}

}  // namespace
}  // namespace lpv
