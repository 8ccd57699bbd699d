// Verification campaigns (§9.2-9.3, issue 5 item 3): a file lists
// transition tests, a Monte Carlo sample and fault tests of a scheduled loop
// (a plant registered by the program, campaign_plant.h, such as the lesson's
// loop, or a plant model with a gain table), with
// pass/fail criteria; this file parses it into the runs to simulate.
//
// Format "lpv-campaign/1" (JSON object):
//   "name": text (required); "scenario": the name of a registered plant
//   ("lesson", the default, once lpv::lesson::RegisterLesson has run) or
//   "model" (below);
//   "nodes": design nodes of the registered plant's table (not for "model";
//   default the plant's); "dt", "duration" [s];
//   "integrator": "cvode" (default) or "rk4"; "rtol", "atol" (CVODE);
//   "seed": integer (default 1); "recovery_tolerance": |e| band for the
//   recovery time (default 0.05);
//   "criteria": {metric: maximum, ...} over the metrics of CampaignMetrics
//   (rms_error, peak_error, peak_control, saturation_time, recovery_time,
//   schedule_clamped_time, envelope_clamped_time, rate_limited_time,
//   holding_time, fallback_activations, envelope_violations);
//   "transitions": [{"name", "schedule", "reference", "disturbance"}] with
//   time signals (time_signal.h; defaults: the lesson's schedule and
//   reference, no disturbance);
//   "monte_carlo": {"runs": N, "schedule", "reference", "disturbance",
//   "uncertainty": {"a": [lo, hi], "b": [...], "g": [...]} (multiplicative
//   factors on the plant's damping, stiffness and input effectiveness,
//   uniform; a model scenario takes {"A": [lo, hi], "Bu": [lo, hi]},
//   factors on the whole A(rho) and Bu(rho); for a nonlinear file
//   {constant name: [lo, hi]}, factors on its named constants),
//   "sensor_bias": [lo, hi] (on
//   the tracked state's sensor, uniform), "sensor_noise": sigma (every
//   state, Gaussian per sample), "delay_samples": [lo, hi] (integer,
//   uniform), "actuator_tau": [lo, hi] (first-order lag [s] of every
//   actuator, uniform)};
//   "faults": [{"name", "kind", "start", "duration", "value", "state"}] with
//   kind schedule_dropout (the scheduling measurement is invalid: the
//   conditioner holds its last valid value), schedule_stuck (frozen at its
//   value at "start"), position_bias (+value on the sensor of state
//   "state", default 0: the lesson's position), rate_sensor_stuck (the
//   sensor of state "state", default 1: the lesson's rate, frozen),
//   control_limit (|u_i| <= value for the whole run), latency (value
//   samples of measurement delay for the whole run); each fault run uses
//   the first transition's signals (or the defaults).
//
// Scenario "model": the plant x' = A(rho) x + Bu(rho) (u_a + d e_0) of an
// lpv-problem/1 file, scheduled by its parameters (not a polytope), or the
// nonlinear plant x' = f(x, rho, u_a + d e_0) of an lpv-nonlinear/1 file
// with inputs, under the runtime with a gain table (lpv-gain-table/1, e.g.
// from `lpv synthesize --table-out`) whose grid, states and inputs match
// the model (CheckTableMatchesModel; for a nonlinear file: the grid axes
// are its parameters and the table's states and inputs its names, in
// order); d is the disturbance, added to the first control input; u_a the
// actuators' output. Keys:
//   "model", "table": file paths (required; relative to the campaign
//   file's directory);
//   "tracked_state": state index the reference tracks (default 0); the
//   table has at most one reference; without one the error is -x of that
//   state (a regulator) and no run may give a "reference";
//   "control_limit": |u_i| <= this for every input (default: none);
//   "conditioner": {"tau": s (default 0.05), "rate_limit": units/s}: one
//   filter time constant for every scheduling channel, and one rate limit
//   (default: each channel the largest |rate| of its parameter's certified
//   rate bound, none for an unbounded or time-invariant parameter); each
//   channel's envelope is its parameter's [min, max];
//   a "schedule" is one time signal for a one-parameter model, or an object
//   {parameter name: time signal}; parameters not named (and every
//   parameter of a run without a schedule) stay at their nominal value;
//   "reference" defaults to 0.
// The plant's coefficients are taken at the true schedule clamped to the
// parameters' box; envelope_violations counts samples whose raw schedule
// leaves it.
//
// Every random draw comes from a generator seeded by (seed, run index), so a
// run is the same whichever thread or shard simulates it.
#ifndef LPV_CAMPAIGN_CAMPAIGN_H_
#define LPV_CAMPAIGN_CAMPAIGN_H_

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "lpv/campaign/time_signal.h"
#include "lpv/falsify/nonlinear_problem_file.h"
#include "lpv/model/lpv_model.h"
#include "lpv/schedule/gain_table.h"

namespace lpv {

/// A fault injected into one run.
struct CampaignFault {
  enum class Kind { kScheduleDropout, kScheduleStuck, kPositionBias, kRateSensorStuck, kControlLimit, kLatency };
  Kind kind = Kind::kScheduleDropout;
  double start = 0.0;
  double duration = 0.0;  ///< [s]; infinite for control_limit and latency
  double value = 0.0;
  /// Sensor faults: the state whose sensor fails (position_bias default 0,
  /// rate_sensor_stuck default 1).
  std::size_t state = 0;
  bool Active(double t) const { return t >= start && t < start + duration; }
};

/// Everything one simulation needs.
struct CampaignRun {
  std::size_t index = 0;
  std::string name;
  std::string kind;  ///< "transition", "monte_carlo" or "fault"
  /// One signal per scheduling parameter (the lesson: one).
  std::vector<TimeSignal> schedule;
  TimeSignal reference, disturbance;
  double scale_a = 1.0, scale_b = 1.0, scale_g = 1.0;  ///< lesson: a, b, g factors
  double scale_A = 1.0, scale_Bu = 1.0;                ///< model: A(rho), Bu(rho) factors
  /// Nonlinear model: a factor per named constant of the file (empty: 1).
  std::vector<double> constant_scale;
  double sensor_bias = 0.0;   ///< on the tracked state's sensor
  double sensor_noise = 0.0;  ///< standard deviation, every state
  int delay_samples = 0;
  double actuator_tau = 0.0;  ///< 0: ideal actuator
  double control_limit = 8.0;  ///< |u_i| limit (inf: none)
  std::vector<CampaignFault> faults;
  std::uint64_t seed = 1;  ///< this run's noise seed
};

struct Campaign {
  std::string name;
  std::string source;
  std::string scenario = "lesson";  ///< a registered plant (campaign_plant.h; the file default "lesson") or "model"
  std::vector<double> nodes;        ///< lesson: the table's nodes
  /// Model scenario: the plant, its gain table (loaded and checked by
  /// ParseCampaign), their paths as given, the tracked state and the
  /// conditioner's filter and rate limit (the same for every channel).
  std::shared_ptr<const LpvModel> model;             ///< an lpv-problem/1 plant, or
  std::shared_ptr<const NonlinearProblem> nonlinear;  ///< an lpv-nonlinear/1 plant
  std::shared_ptr<const GainTable> table;
  std::string model_path, table_path;
  std::size_t tracked_state = 0;
  double schedule_tau = 0.05;
  /// Absent: each channel its parameter's rate bound (see above).
  std::optional<double> schedule_rate_limit;
  double dt = 0.002;
  double duration = 40.0;
  std::string integrator = "cvode";
  double rtol = 1e-8, atol = 1e-10;
  std::uint64_t seed = 1;
  double recovery_tolerance = 0.05;
  std::map<std::string, double> criteria;  ///< metric -> largest value that passes
  std::vector<CampaignRun> runs;
};

/// The scheduling parameters of a model campaign's plant (linear or
/// nonlinear); std::logic_error for a lesson campaign.
const ParameterSet& PlantParameters(const Campaign& campaign);

/// The metric names criteria may use.
const std::vector<std::string>& CampaignMetricNames();

/// Parses a campaign document; a model scenario's files are read relative
/// to `base_dir` (empty: the working directory). Throws InputError (source
/// `source`, the field's path) for anything malformed: a wrong format tag,
/// a missing name, an unknown key, scenario, integrator, metric or fault
/// kind, a bad signal, an empty or inverted range, a negative count, or no
/// runs; for a model scenario also a model or table that cannot be loaded
/// or do not match, a polytopic model, a table with more than one
/// reference, a tracked state or fault state out of range (also a
/// rate_sensor_stuck fault's default state 1 on a one-state model), a
/// single schedule signal for a model with several parameters, a schedule
/// naming an unknown parameter, a reference for a table without
/// references, lesson-only keys (nodes, uncertainty a/b/g).
Campaign ParseCampaign(const std::string& json_text, const std::string& source,
                       const std::string& base_dir = "");
/// Reads `path` and parses it with its directory as base_dir.
Campaign LoadCampaign(const std::string& path);

/// The 64-bit seed of run `index` (SplitMix64 of seed and index).
std::uint64_t RunSeed(std::uint64_t seed, std::size_t index);

}  // namespace lpv

#endif  // LPV_CAMPAIGN_CAMPAIGN_H_
