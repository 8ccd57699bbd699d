// Tests of campaigns of scenario "model" (lpv/campaign/model_campaign.h):
// the sampled-data loop against its exact discretisation (a scalar plant
// with factors, a disturbance and a reference; the two-parameter pitch axis
// held at a grid node, with a sensor bias on a chosen state), the
// schedule's parameters in their places, envelope violations, the
// conditioner's default rate limit, nonlinear plant files (a linear one
// against the linear model, the Duffing plant against an RK4 loop written
// here), runs identical for
// any thread count and sharding, the example file, and malformed files.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <unsupported/Eigen/MatrixFunctions>

#include "lpv/campaign/campaign.h"
#include "lpv/campaign/campaign_result.h"
#include "lpv/campaign/campaign_runner.h"
#include "lpv/core/error.h"
#include "lpv/model/problem_file.h"
#include "lpv/schedule/gain_table.h"
#include "tests/support/cli_runner.h"

namespace lpv {
namespace {

using nlohmann::json;

std::string Problems() { return std::string(LPV_SOURCE_DIR) + "/problems"; }

// x' = -x + [1 0.5] u over s in [0, 1] (constant matrices; two inputs, the
// disturbance enters the first), u = -[1; 0.4] x + [2; 0] r.
const char* kScalarModel = R"({"format": "lpv-problem/1", "name": "scalar",
  "parameters": [{"name": "s", "min": 0, "max": 1}],
  "states": [{"name": "x"}], "inputs": [{"name": "u0"}, {"name": "u1"}], "A": [[-1]], "Bu": [[1, 0.5]]})";
const char* kScalarTable = R"({"format": "lpv-gain-table/1", "name": "scalar", "version": 1,
  "grid": [{"name": "s", "unit": "", "points": [0, 1]}], "states": [{"name": "x", "unit": ""}],
  "inputs": [{"name": "u0", "unit": ""}, {"name": "u1", "unit": ""}], "references": [{"name": "r", "unit": ""}],
  "nodes": [{"K": [[1], [0.4]], "Kr": [[2], [0]], "x_trim": [0], "u_trim": [0, 0]},
            {"K": [[1], [0.4]], "Kr": [[2], [0]], "x_trim": [0], "u_trim": [0, 0]}]})";

// Writes the scalar model and table to scratch files (absolute paths in
// the campaign).
json ScalarCampaign() {
  const std::string model = testing_support::ScratchPath("scalar_model.json");
  const std::string table = testing_support::ScratchPath("scalar_table.json");
  std::ofstream(model) << kScalarModel;
  std::ofstream(table) << kScalarTable;
  json doc = json::parse(R"({
    "format": "lpv-campaign/1", "name": "scalar", "scenario": "model",
    "dt": 0.01, "duration": 3, "integrator": "cvode", "rtol": 1e-11, "atol": 1e-13, "recovery_tolerance": 0.05,
    "transitions": [{"name": "step", "schedule": 0.5, "reference": {"type": "step", "at": 0, "to": 1}},
                    {"name": "disturbed", "schedule": 0.5, "reference": {"type": "step", "at": 0, "to": 1},
                     "disturbance": 0.3}],
    "monte_carlo": {"runs": 1, "schedule": 0.5, "reference": {"type": "step", "at": 0, "to": 1},
                    "disturbance": 0.3, "uncertainty": {"A": 2, "Bu": 0.5}, "actuator_tau": 0.2}})");
  doc["model"] = model;
  doc["table"] = table;
  return doc;
}

// The exact sampled-data loop of x' = a x + b' (u_a + d e_0), u_a' = (u -
// u_a) / tau (tau = 0: u_a = u), u_k = -K x_k + Kr r held over each
// interval, r = 1 from t = 0: the matrix exponential of z = (x, u_a, u, d)
// over dt. e_RMS (sample mean, N + 1 samples), e_max and the recovery time
// into |e| <= tol (the whole run when |e| is still outside at its end, as
// campaign_loop.h defines it).
struct Expected {
  double rms = 0.0, peak = 0.0, recovery = 0.0;
};
Expected ScalarLoop(double a, const Eigen::Vector2d& b, double d, double tau, double dt, int steps, double tol) {
  const Eigen::Vector2d K(1.0, 0.4), Kr(2.0, 0.0);
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(6, 6);  // z = (x, ua0, ua1, u0, u1, d)
  M(0, 0) = a;
  if (tau > 0.0) {
    M.block(0, 1, 1, 2) = b.transpose();
    M.block(1, 1, 2, 2) = -Eigen::Matrix2d::Identity() / tau;
    M.block(1, 3, 2, 2) = Eigen::Matrix2d::Identity() / tau;
  } else {
    M.block(0, 3, 1, 2) = b.transpose();
  }
  M(0, 5) = b(0);
  const Eigen::MatrixXd E = (M * dt).exp();
  Eigen::VectorXd z = Eigen::VectorXd::Zero(6);
  z(5) = d;
  double sum = 0.0;
  bool outside = false;
  Expected e;
  for (int k = 0; k <= steps; ++k) {
    const double err = 1.0 - z(0);
    sum += err * err;
    e.peak = std::max(e.peak, std::abs(err));
    outside = std::abs(err) > tol;
    if (outside) e.recovery = k * dt + dt;
    z.segment(3, 2) = -K * z(0) + Kr;
    z = E * z;
  }
  e.rms = std::sqrt(sum / (steps + 1));
  e.recovery = outside ? steps * dt : std::min(e.recovery, steps * dt);
  return e;
}

TEST(ModelCampaignTest, ScalarLoopIsTheExactDiscretisation) {
  const Campaign c = ParseCampaign(ScalarCampaign().dump(), "scalar campaign");
  ASSERT_EQ(c.runs.size(), 3u);
  EXPECT_EQ(c.runs[2].scale_A, 2.0);
  EXPECT_EQ(c.runs[2].scale_Bu, 0.5);
  EXPECT_EQ(c.runs[2].actuator_tau, 0.2);
  const std::vector<CampaignResult> r = RunCampaign(c, {2, 0, 1, {}});
  ASSERT_EQ(r.size(), 3u);
  // The closed loops: x' = -2.2 x + 2 (+ 0.3), and with the factors and
  // the actuators' lag x' = -2 x + 0.5 ([1 0.5] u_a + 0.3).
  const Eigen::Vector2d b(1.0, 0.5);
  const Expected nominal = ScalarLoop(-1.0, b, 0.0, 0.0, 0.01, 300, 0.05);
  const Expected disturbed = ScalarLoop(-1.0, b, 0.3, 0.0, 0.01, 300, 0.05);
  const Expected varied = ScalarLoop(-2.0, 0.5 * b, 0.3, 0.2, 0.01, 300, 0.05);
  // x -> 2 / 2.2 (e -> 0.09, outside the 0.05 band to the end), 2.3 / 2.2
  // (e -> -0.045: inside after about 1.1 s) and 1.15 / 2.6 (outside).
  EXPECT_EQ(nominal.recovery, 3.0);
  EXPECT_LT(disturbed.recovery, 2.0);
  EXPECT_EQ(varied.recovery, 3.0);
  const std::vector<const Expected*> expected = {&nominal, &disturbed, &varied};
  for (std::size_t k = 0; k < 3; ++k) {
    SCOPED_TRACE(r[k].name);
    ASSERT_TRUE(r[k].completed) << r[k].status;
    // CVODE at rtol 1e-11 against the matrix exponential: 1e-8 relative is
    // far above the integration error and far below any wiring error (a
    // lost factor, input or lag changes e_RMS by more than 1e-3).
    EXPECT_NEAR(r[k].metrics.rms_error, expected[k]->rms, 1e-8 * expected[k]->rms);
    EXPECT_NEAR(r[k].metrics.peak_error, expected[k]->peak, 1e-8);
    EXPECT_NEAR(r[k].metrics.recovery_time, expected[k]->recovery, 1e-12);
    EXPECT_EQ(r[k].metrics.envelope_violations, 0.0);
  }
  EXPECT_GT(std::abs(r[1].metrics.rms_error - r[0].metrics.rms_error), 1e-3);
  EXPECT_GT(std::abs(r[2].metrics.rms_error - r[1].metrics.rms_error), 1e-3);
}

json PitchCampaign() {
  return json::parse(R"({
    "format": "lpv-campaign/1", "name": "pitch", "scenario": "model",
    "model": "gridded_pitch_axis.json", "table": "gridded_pitch_axis_table.json",
    "dt": 0.01, "duration": 6, "integrator": "cvode", "rtol": 1e-10, "atol": 1e-12,
    "conditioner": {"tau": 0.05, "rate_limit": 100},
    "transitions": [{"name": "held", "schedule": {"airspeed": 60, "altitude": 3000}, "disturbance": 0.02},
                    {"name": "out of the envelope",
                     "schedule": {"airspeed": {"type": "ramp", "from": 70, "to": 90, "start": 1, "rate": 4}},
                     "disturbance": 0.02}],
    "monte_carlo": {"runs": 3, "schedule": {"airspeed": {"type": "ramp", "from": 40, "to": 80, "start": 0, "rate": 8}},
                    "disturbance": 0.02, "uncertainty": {"A": [0.9, 1.1], "Bu": [0.8, 1.2]},
                    "sensor_noise": 1e-4, "delay_samples": [0, 2], "actuator_tau": [0, 0.05]},
    "faults": [{"name": "gyro stuck", "kind": "rate_sensor_stuck", "state": 1, "start": 1, "duration": 2},
               {"name": "alpha bias", "kind": "position_bias", "state": 0, "start": 1, "duration": 2, "value": 0.01},
               {"name": "gyro bias", "kind": "position_bias", "state": 1, "value": 0.01}]})");
}

TEST(ModelCampaignTest, TwoParameterLoopHeldAtANodeIsTheExactDiscretisation) {
  const Campaign c = ParseCampaign(PitchCampaign().dump(), "pitch campaign", Problems());
  ASSERT_EQ(c.runs[0].schedule.size(), 2u);
  // Altitude is not named in the second transition: it stays at the
  // parameter's nominal value (the middle of [0, 3000]).
  EXPECT_EQ(c.runs[1].schedule[1].Evaluate(3.0), 1500.0);
  const std::vector<CampaignResult> r = RunCampaign(c, {1, 0, 1, {}});
  for (const CampaignResult& x : r) EXPECT_TRUE(x.completed) << x.name << ": " << x.status;

  // At airspeed 60, altitude 3000 (node 3, first axis slowest) the loop is
  // LTI: x_{k+1} = Phi x_k + Gamma (u_k + d), u_k = -K x_k, error -alpha.
  const LpvModel model = LoadProblemFile(Problems() + "/gridded_pitch_axis.json").model;
  const GainTable table = GainTable::Load(Problems() + "/gridded_pitch_axis_table.json");
  Eigen::VectorXd rho(2);
  rho << 60.0, 3000.0;
  const Eigen::MatrixXd A = model.a().Evaluate(rho), B = model.bu().Evaluate(rho);
  const Eigen::MatrixXd K = table.nodes()[3].K;
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(3, 3);
  M.topLeftCorner(2, 2) = A * 0.01;
  M.topRightCorner(2, 1) = B * 0.01;
  const Eigen::MatrixXd E = M.exp();
  const Eigen::MatrixXd Phi = E.topLeftCorner(2, 2), Gamma = E.topRightCorner(2, 1);
  // A bias b on the q sensor for the whole run is the input disturbance
  // -K_q b: the "gyro bias" fault run (the first transition's signals).
  const auto exact = [&](double d, double* peak) {
    Eigen::Vector2d x = Eigen::Vector2d::Zero();
    double sum = 0.0;
    *peak = 0.0;
    for (int k = 0; k <= 600; ++k) {
      sum += x(0) * x(0);
      *peak = std::max(*peak, std::abs(x(0)));
      const double u = -(K * x)(0);
      x = Phi * x + Gamma * (u + d);
    }
    return std::sqrt(sum / 601.0);
  };
  double peak = 0.0, peak_bias = 0.0;
  const double rms = exact(0.02, &peak);
  const double rms_bias = exact(0.02 - K(0, 1) * 0.01, &peak_bias);
  // CVODE at rtol 1e-10: 1e-7 relative.
  EXPECT_NEAR(r[0].metrics.rms_error, rms, 1e-7 * rms);
  EXPECT_NEAR(r[0].metrics.peak_error, peak, 1e-7 * peak);
  EXPECT_GT(rms, 1e-3);  // the disturbance moves alpha
  const CampaignResult& gyro_bias = r[7];
  ASSERT_EQ(gyro_bias.name, "gyro bias");
  EXPECT_NEAR(gyro_bias.metrics.rms_error, rms_bias, 1e-7 * rms_bias);
  EXPECT_NEAR(gyro_bias.metrics.peak_error, peak_bias, 1e-7 * peak_bias);
  EXPECT_GT(std::abs(rms_bias - rms), 1e-4);

  // Airspeed 70 -> 90 at 4 m/s^2 leaves [40, 80] at t = 3.5 s: the samples
  // at t = 3.51 .. 6 are violations (250 of them); the conditioned value,
  // a first-order filter (tau 0.05 s) lagging the ramp by tau, reaches 80
  // and is clamped from t = 3.55 s: 2.45 s.
  EXPECT_EQ(r[1].metrics.envelope_violations, 250.0);
  EXPECT_NEAR(r[1].metrics.envelope_clamped_time, 2.45, 0.011);
  EXPECT_EQ(r[0].metrics.envelope_violations, 0.0);

  // Monte Carlo runs differ from each other; the faults change the loop.
  EXPECT_NE(r[2].metrics.rms_error, r[3].metrics.rms_error);
  const CampaignResult& gyro = r[5];
  const CampaignResult& bias = r[6];
  ASSERT_EQ(gyro.name, "gyro stuck");
  EXPECT_GT(std::abs(gyro.metrics.rms_error - r[0].metrics.rms_error), 1e-6);
  EXPECT_GT(std::abs(bias.metrics.rms_error - r[0].metrics.rms_error), 1e-6);
}

TEST(ModelCampaignTest, TheConditionerLimitsToTheCertifiedRateByDefault) {
  json doc = PitchCampaign();
  doc.erase("conditioner");
  const Campaign c = ParseCampaign(doc.dump(), "pitch campaign", Problems());
  EXPECT_FALSE(c.schedule_rate_limit.has_value());
  const std::vector<CampaignResult> r = RunCampaign(c, {2, 0, 1, {}});
  // The ramp at 4 m/s^2 from t = 1 s is followed at the certified 2 m/s^2
  // (gridded_pitch_axis.json): rate-limited from about 1 s to the end, and
  // 80 m/s is not reached by the controller before t = 6 s.
  EXPECT_GT(r[1].metrics.rate_limited_time, 4.5);
  EXPECT_EQ(r[1].metrics.envelope_clamped_time, 0.0);
  EXPECT_EQ(r[1].metrics.envelope_violations, 250.0);  // the raw schedule still leaves it
  EXPECT_EQ(r[0].metrics.rate_limited_time, 0.0);      // held: nothing to limit
  // With the campaign's own limit (100 m/s^2, PitchCampaign) the filter
  // follows the ramp; it is limited only once the raw value runs more than
  // tau * 100 = 5 m/s beyond the clamped 80 m/s (raw > 85 from t = 4.75 s).
  const std::vector<CampaignResult> free = RunCampaign(ParseCampaign(PitchCampaign().dump(), "pitch", Problems()), {2, 0, 1, {}});
  EXPECT_NEAR(free[1].metrics.rate_limited_time, 1.25, 0.02);
}

std::string Dump(const std::vector<CampaignResult>& results) {
  json all = json::array();
  for (const CampaignResult& r : results) all.push_back(ResultJson(r));
  return all.dump();
}

TEST(ModelCampaignTest, ResultsDoNotDependOnThreadsOrShards) {
  const Campaign c = ParseCampaign(PitchCampaign().dump(), "pitch campaign", Problems());
  const std::vector<CampaignResult> one = RunCampaign(c, {1, 0, 1, {}});
  EXPECT_EQ(Dump(RunCampaign(c, {2, 0, 1, {}})), Dump(one));
  std::vector<json> docs;
  for (std::size_t s = 0; s < 2; ++s) docs.push_back(ResultsDocument(c, RunCampaign(c, {2, s, 2, {}}), s, 2));
  EXPECT_EQ(Dump(MergeResults({docs[1], docs[0]}, {"b", "a"}).results), Dump(one));
}

TEST(ModelCampaignTest, TheExampleFileRunsAndPasses) {
  const std::string file = Problems() + "/gridded_pitch_axis_campaign.json";
  const auto out = testing_support::RunLpv("campaign " + file + " --threads 2 --json");
  ASSERT_EQ(out.status, 0) << out.err;
  const json doc = json::parse(out.out);
  ASSERT_EQ(doc.at("runs").size(), 25u);
  bool saturated = false, held = false;
  for (const json& run : doc.at("runs")) {
    EXPECT_TRUE(run.at("passed").get<bool>()) << run.dump();
    saturated = saturated || run.at("metrics").at("saturation_time").get<double>() > 0.0;
    held = held || run.at("metrics").at("holding_time").get<double>() > 0.0;
  }
  EXPECT_TRUE(saturated);  // the elevator-limit fault is reached
  EXPECT_TRUE(held);       // the dropout is held by the conditioner
}

// The scalar plant as an lpv-nonlinear/1 file: the same loop as the linear
// model (the expression evaluates the same sums).
TEST(ModelCampaignTest, NonlinearFileOfALinearPlantIsTheLinearModel) {
  const std::string file = testing_support::ScratchPath("scalar_plant_nonlinear.json");
  std::ofstream(file) << R"({"format": "lpv-nonlinear/1", "parameters": [{"name": "s", "min": 0, "max": 1}],
    "states": ["x"], "inputs": ["u0", "u1"], "f": ["-x + u0 + 0.5 * u1"]})";
  json linear = ScalarCampaign();
  linear["monte_carlo"].erase("uncertainty");  // factors on A and Bu are for linear files
  json nonlinear = linear;
  nonlinear["model"] = file;
  const Campaign cl = ParseCampaign(linear.dump(), "linear");
  const Campaign cn = ParseCampaign(nonlinear.dump(), "nonlinear");
  ASSERT_NE(cn.nonlinear, nullptr);
  const std::vector<CampaignResult> rl = RunCampaign(cl, {1, 0, 1, {}}), rn = RunCampaign(cn, {1, 0, 1, {}});
  ASSERT_EQ(rl.size(), rn.size());
  for (std::size_t k = 0; k < rl.size(); ++k) {
    SCOPED_TRACE(rl[k].name);
    ASSERT_TRUE(rn[k].completed) << rn[k].status;
    // Both CVODE at rtol 1e-11 on right-hand sides equal to roundoff.
    EXPECT_NEAR(rn[k].metrics.rms_error, rl[k].metrics.rms_error, 1e-9 * rl[k].metrics.rms_error);
    EXPECT_NEAR(rn[k].metrics.peak_error, rl[k].metrics.peak_error, 1e-9);
    EXPECT_NEAR(rn[k].metrics.peak_control, rl[k].metrics.peak_control, 1e-9);
    EXPECT_EQ(rn[k].metrics.recovery_time, rl[k].metrics.recovery_time);
  }
}

// problems/nonlinear/duffing_plant.json held at k = 1 (a node: K = [1 1.6],
// Kr = 2), a step to 1 at 0.5 s, with the file's constants and with Monte
// Carlo factors on them: against the sampled-data loop integrated here by
// RK4 with 100 substeps per control interval.
TEST(ModelCampaignTest, NonlinearPlantIsTheSampledDataLoop) {
  const json doc = json::parse(R"({
    "format": "lpv-campaign/1", "name": "duffing", "scenario": "model",
    "model": "nonlinear/duffing_plant.json", "table": "nonlinear/duffing_plant_table.json",
    "dt": 0.01, "duration": 5, "integrator": "cvode", "rtol": 1e-11, "atol": 1e-13,
    "transitions": [{"name": "step", "schedule": 1, "reference": {"type": "step", "at": 0.5, "to": 1}}],
    "monte_carlo": {"runs": 1, "schedule": 1, "reference": {"type": "step", "at": 0.5, "to": 1},
                    "uncertainty": {"c": 0.5, "h": 2}}})");
  const std::vector<CampaignResult> r = RunCampaign(ParseCampaign(doc.dump(), "duffing", Problems()), {1, 0, 1, {}});
  ASSERT_EQ(r.size(), 2u);
  // The file's damping c = 0.4 and hardening h = 0.5, then the Monte Carlo
  // run's factors 0.5 and 2 on them.
  const auto loop = [](double c, double hard, Eigen::Vector2d* x_end, double* peak, double* peak_u) {
    const auto f = [&](const Eigen::Vector2d& x, double u) {
      return Eigen::Vector2d(x(1), -x(0) - c * x(1) - hard * x(0) * x(0) * x(0) + u);
    };
    Eigen::Vector2d x = Eigen::Vector2d::Zero();
    double sum = 0.0;
    *peak = *peak_u = 0.0;
    const int substeps = 100;
    const double h = 0.01 / substeps;
    for (int k = 0; k <= 500; ++k) {
      const double ref = k * 0.01 >= 0.5 ? 1.0 : 0.0;
      const double e = ref - x(0);
      sum += e * e;
      *peak = std::max(*peak, std::abs(e));
      const double u = -x(0) - 1.6 * x(1) + 2.0 * ref;
      *peak_u = std::max(*peak_u, std::abs(u));
      for (int s = 0; s < substeps; ++s) {
        const Eigen::Vector2d k1 = f(x, u), k2 = f(x + 0.5 * h * k1, u), k3 = f(x + 0.5 * h * k2, u),
                              k4 = f(x + h * k3, u);
        x += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
      }
    }
    *x_end = x;
    return std::sqrt(sum / 501.0);
  };
  for (std::size_t run = 0; run < 2; ++run) {
    SCOPED_TRACE(r[run].name);
    ASSERT_TRUE(r[run].completed) << r[run].status;
    Eigen::Vector2d x;
    double peak = 0.0, peak_u = 0.0;
    const double rms = run == 0 ? loop(0.4, 0.5, &x, &peak, &peak_u) : loop(0.2, 1.0, &x, &peak, &peak_u);
    // RK4 at h = 1e-4 (error ~1e-16 per step) and CVODE at rtol 1e-11: 1e-8.
    EXPECT_NEAR(r[run].metrics.rms_error, rms, 1e-8 * rms);
    EXPECT_NEAR(r[run].metrics.peak_control, peak_u, 1e-8 * peak_u);
    EXPECT_EQ(r[run].metrics.peak_error, peak);  // the step itself: e = 1 at t = 0.5
    if (run == 0) {
      // The hardening spring: x settles at 0.8477 (2 x + 0.5 x^3 = 2), not
      // 1; 4.5 s after the step the transient (like e^-t) is below 1e-2.
      EXPECT_NEAR(x(0), 0.8477, 1e-2);
      EXPECT_LT(x(0), 0.9);
    }
  }
  EXPECT_GT(std::abs(r[1].metrics.rms_error - r[0].metrics.rms_error), 1e-3);
}

TEST(ModelCampaignTest, TheNonlinearExampleFindsItsLimits) {
  const std::string file = Problems() + "/nonlinear/duffing_plant_campaign.json";
  const auto out = testing_support::RunLpv("campaign " + file + " --threads 2 --json");
  ASSERT_EQ(out.status, 0) << out.err;
  const json doc = json::parse(out.out);
  ASSERT_EQ(doc.at("runs").size(), 20u);
  // Two findings, both physical (duffing_plant.json's notes): the large step
  // settles at 0.848 (no integral action against the hardening spring), and
  // the 0.8 force limit is below the 1.06 needed to hold x = 0.5 at k = 2.
  // The Monte Carlo draws that fail are those that harden the spring beyond
  // the file's h = 0.5 (a larger offset of a law without integral action);
  // none with h at most its nominal value fails.
  const Campaign c = LoadCampaign(file);
  std::vector<std::string> failed;
  for (std::size_t k = 0; k < doc.at("runs").size(); ++k) {
    const json& run = doc.at("runs")[k];
    const bool passed = run.at("passed").get<bool>();
    if (c.runs[k].kind == "monte_carlo") {
      ASSERT_EQ(c.runs[k].constant_scale.size(), 2u);
      if (!passed) {
        EXPECT_GT(c.runs[k].constant_scale[1], 1.0) << run.dump();
      }
      if (c.runs[k].constant_scale[1] <= 1.0) {
        EXPECT_TRUE(passed) << run.dump();
      }
      continue;
    }
    if (!passed) failed.push_back(run.at("name").get<std::string>());
  }
  EXPECT_EQ(failed, (std::vector<std::string>{"large step 1.0 at k = 1", "force limit 0.8"}));
}

std::string ErrorOf(const json& doc, const std::string& dir) {
  try {
    ParseCampaign(doc.dump(), "bad campaign", dir);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(ModelCampaignTest, MalformedModelCampaignsNameTheField) {
  const std::string dir;
  const auto expect = [&](json doc, const std::string& needle) {
    const std::string what = ErrorOf(doc, dir);
    EXPECT_NE(what.find(needle), std::string::npos) << what;
  };
  json d = ScalarCampaign();
  d.erase("model");
  expect(d, "model: is required");
  d = ScalarCampaign();
  d["table"] = "missing_table.json";
  expect(d, "missing_table.json");
  d = ScalarCampaign();
  d["model"] = Problems() + "/polytope_two_vertex.json";
  expect(d, "scheduled by parameters");
  d = ScalarCampaign();
  d["model"] = Problems() + "/gridded_pitch_axis.json";  // another grid and states than the table
  expect(d, "gain table");
  d = ScalarCampaign();
  d["tracked_state"] = 1;
  expect(d, "tracked_state");
  d = ScalarCampaign();
  d["nodes"] = {0, 1};
  expect(d, "nodes: is for a registered plant's scenario only");
  d = ScalarCampaign();
  d["monte_carlo"]["uncertainty"] = {{"a", 2}};
  expect(d, "monte_carlo.uncertainty.a: unknown key");
  d = ScalarCampaign();
  d["transitions"][0]["schedule"] = {{"speed", 0.5}};
  expect(d, "transitions[0].schedule.speed: not a parameter");
  d = ScalarCampaign();
  d["faults"] = {{{"kind", "rate_sensor_stuck"}, {"state", 1}}};
  expect(d, "faults[0].state: must be a state index in 0..0");
  d = ScalarCampaign();
  d["faults"] = {{{"kind", "rate_sensor_stuck"}}};  // the default state 1 does not exist
  expect(d, "faults[0].state: must be a state index in 0..0 (the default");
  d = ScalarCampaign();
  d["faults"] = {{{"kind", "latency"}, {"value", 2}, {"state", 0}}};
  expect(d, "sensor faults");
  d = ScalarCampaign();
  d["control_limit"] = 0;
  expect(d, "control_limit: must be > 0");
  d = ScalarCampaign();
  d["conditioner"] = {{"tau", -1}};
  expect(d, "conditioner.tau");
  d = ScalarCampaign();
  d["scenario"] = "plant";
  expect(d, "scenario");

  // The pitch axis: two parameters, a table without references.
  json p = PitchCampaign();
  p["transitions"][0]["schedule"] = 60;
  EXPECT_NE(ErrorOf(p, Problems()).find("2 parameters"), std::string::npos) << ErrorOf(p, Problems());
  p = PitchCampaign();
  p["transitions"][0]["reference"] = 1;
  EXPECT_NE(ErrorOf(p, Problems()).find("no reference"), std::string::npos) << ErrorOf(p, Problems());

  // Nonlinear files: a closed loop (no inputs), a table over other names,
  // factors on A and Bu (only on the file's constants).
  json n = ScalarCampaign();
  n["model"] = Problems() + "/nonlinear/pumped_duffing.json";
  EXPECT_NE(ErrorOf(n, "").find("without inputs"), std::string::npos) << ErrorOf(n, "");
  n = ScalarCampaign();
  n["model"] = Problems() + "/nonlinear/duffing_plant.json";
  EXPECT_NE(ErrorOf(n, "").find("grid axes [s] are not the plant's parameters [k]"), std::string::npos)
      << ErrorOf(n, "");
  n = json::parse(R"({"format": "lpv-campaign/1", "name": "d", "scenario": "model",
    "model": "nonlinear/duffing_plant.json", "table": "nonlinear/duffing_plant_table.json",
    "monte_carlo": {"runs": 1, "uncertainty": {"A": 2}}})");
  EXPECT_NE(ErrorOf(n, Problems()).find("monte_carlo.uncertainty.A: unknown key"), std::string::npos)
      << ErrorOf(n, Problems());

  // Model keys in a lesson campaign.
  json l = json::parse(R"({"format": "lpv-campaign/1", "name": "l", "control_limit": 2,
                           "transitions": [{"name": "t"}]})");
  EXPECT_NE(ErrorOf(l, "").find("control_limit: is for scenario \"model\" only"), std::string::npos)
      << ErrorOf(l, "");
}

}  // namespace
}  // namespace lpv
