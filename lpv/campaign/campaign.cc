#include "lpv/campaign/campaign.h"

#include <cmath>
#include <filesystem>
#include <limits>
#include <random>
#include <set>
#include <stdexcept>

#include "lpv/core/internal/file_format.h"
#include "lpv/core/internal/json_keys.h"
#include "lpv/core/internal/json_text.h"
#include "lpv/core/internal/json_values.h"
#include "lpv/core/error.h"
#include "lpv/core/input_file.h"
#include "lpv/model/problem_file.h"
#include "lpv/schedule/table_model_check.h"
#include "lpv/campaign/campaign_plant.h"

namespace lpv {

namespace {

using Json = nlohmann::json;

// An object whose keys are all in `allowed` (the message of an unknown one
// lists them).
void AllowKeys(const Json& object, const std::set<std::string>& allowed, const std::string& source,
               const std::string& field) {
  internal::RequireObject(object, source, field);
  internal::RejectUnknownKeys(object, source, field, allowed);
}

// A number of magnitude at most 1e100 (lpv/core/input_limits.h), as in the
// other loaders.
double Finite(const Json& v, const std::string& source, const std::string& field) {
  return internal::ReadNumber(v, source, field);
}

// A whole number in [0, max] (2.0 counts; 2.5 does not).
std::size_t Count(const Json& v, const std::string& source, const std::string& field, std::int64_t max) {
  return static_cast<std::size_t>(internal::ReadInteger(v, source, field, 0, max));
}

// [lo, hi] with lo <= hi (a single number means [v, v]).
std::pair<double, double> Range(const Json& v, const std::string& source, const std::string& field) {
  if (v.is_number()) {
    const double x = Finite(v, source, field);
    return {x, x};
  }
  if (!v.is_array() || v.size() != 2) ThrowInputError(source, field, "must be a number or [lo, hi]", internal::QuoteJson(v));
  const double lo = Finite(v[0], source, field + "[0]"), hi = Finite(v[1], source, field + "[1]");
  if (lo > hi) ThrowInputError(source, field, "lo must be <= hi", internal::QuoteJson(v));
  return {lo, hi};
}

double Draw(std::mt19937_64& rng, std::pair<double, double> r) {
  if (r.first == r.second) return r.first;
  return std::uniform_real_distribution<double>(r.first, r.second)(rng);
}

struct Signals {
  std::vector<TimeSignal> schedule;
  TimeSignal reference, disturbance;
};

// Schedule and reference of a run: a registered plant's defaults, or for a model one
// signal per parameter (nominal when not named) and a zero reference.
Signals ParseSignals(const Json& object, const Campaign& c, const std::string& source, const std::string& field,
                     std::uint64_t seed) {
  Signals s;
  if (const RegisteredCampaignPlant* plant = FindCampaignPlant(c.scenario)) {
    s.schedule.push_back(object.contains("schedule")
                             ? TimeSignal::Parse(object.at("schedule"), source, field + ".schedule", seed)
                             : TimeSignal::Parse(Json{{"type", plant->default_schedule}}, source, field, seed));
    s.reference = object.contains("reference")
                      ? TimeSignal::Parse(object.at("reference"), source, field + ".reference", seed + 1)
                      : TimeSignal::Parse(Json{{"type", plant->default_reference}}, source, field, seed);
  } else {
    const ParameterSet& ps = PlantParameters(c);
    for (std::size_t i = 0; i < ps.size(); ++i) s.schedule.push_back(TimeSignal::Constant(ps[i].nominal()));
    if (object.contains("schedule")) {
      const Json& spec = object.at("schedule");
      // A signal is a number or an object with a string "type"; otherwise
      // an object of signals by parameter name.
      const bool single = !spec.is_object() || (spec.contains("type") && spec.at("type").is_string());
      if (single) {
        if (ps.size() != 1) {
          ThrowInputError(source, field + ".schedule",
                          "the model has " + std::to_string(ps.size()) +
                              " parameters: give an object {parameter name: signal}");
        }
        s.schedule[0] = TimeSignal::Parse(spec, source, field + ".schedule", seed);
      } else {
        for (const auto& [name, signal] : spec.items()) {
          const int i = ps.IndexOf(name);
          if (i < 0) ThrowInputError(source, field + ".schedule." + name, "not a parameter of the model");
          // Seeded by the parameter's index, so that naming another
          // parameter leaves this one's noisy path as it was.
          s.schedule[static_cast<std::size_t>(i)] = TimeSignal::Parse(
              signal, source, field + ".schedule." + name, seed + 3 * (static_cast<std::uint64_t>(i) + 1));
        }
      }
    }
    if (object.contains("reference") && c.table->references().empty()) {
      ThrowInputError(source, field + ".reference", "the gain table has no reference input");
    }
    s.reference = object.contains("reference")
                      ? TimeSignal::Parse(object.at("reference"), source, field + ".reference", seed + 1)
                      : TimeSignal::Constant(0.0);
  }
  s.disturbance = object.contains("disturbance")
                      ? TimeSignal::Parse(object.at("disturbance"), source, field + ".disturbance", seed + 2)
                      : TimeSignal::Constant(0.0);
  return s;
}

// A file of a model scenario, relative to base_dir unless absolute.
std::string Resolve(const std::string& path, const std::string& base_dir) {
  const std::filesystem::path p(path);
  if (p.is_absolute() || base_dir.empty()) return path;
  return (std::filesystem::path(base_dir) / p).string();
}

std::string RequiredString(const Json& doc, const std::string& key, const std::string& source) {
  if (!doc.contains(key) || !doc.at(key).is_string() || doc.at(key).get<std::string>().empty()) {
    ThrowInputError(source, key, "is required for scenario \"model\" (a file path)");
  }
  return doc.at(key).get<std::string>();
}

// The model scenario's plant, table and loop settings.
void ParseModelScenario(const Json& doc, const std::string& source, const std::string& base_dir, Campaign* c) {
  c->model_path = RequiredString(doc, "model", source);
  c->table_path = RequiredString(doc, "table", source);
  const std::string model_file = Resolve(c->model_path, base_dir);
  const std::string text = ReadInputFile(model_file, "model file");
  auto table = std::make_shared<const GainTable>(GainTable::Load(Resolve(c->table_path, base_dir)));
  if (IsNonlinearProblemText(text)) {
    auto plant = std::make_shared<const NonlinearProblem>(ParseNonlinearProblem(text, model_file));
    if (plant->inputs.empty()) {
      ThrowInputError(source, "model", "a nonlinear file without inputs is a closed loop: a campaign needs a plant with inputs",
                      c->model_path);
    }
    // The table over the file's parameters, states and inputs, by name.
    const std::vector<std::string> axes = plant->parameters.Names();
    const auto names = [](const SignalList& list) {
      std::vector<std::string> v;
      for (std::size_t i = 0; i < list.size(); ++i) v.push_back(list[i].name);
      return v;
    };
    std::vector<std::string> grid;
    for (std::size_t i = 0; i < table->grid().dims(); ++i) grid.push_back(table->grid().axis(i).name);
    const auto join = [](const std::vector<std::string>& v) {
      std::string t;
      for (const std::string& x : v) t += (t.empty() ? "" : ", ") + x;
      return "[" + t + "]";
    };
    if (grid != axes) ThrowInputError(source, "table", "grid axes " + join(grid) + " are not the plant's parameters " + join(axes));
    for (std::size_t i = 0; i < axes.size(); ++i) {
      const Parameter& q = plant->parameters[i];
      for (double x : table->grid().axis(i).points) {
        if (x < q.min() || x > q.max()) {
          ThrowInputError(source, "table", "grid point " + FormatNumber(x) + " of axis " + q.name() +
                                               " lies outside the parameter's [" + FormatNumber(q.min()) + ", " +
                                               FormatNumber(q.max()) + "]");
        }
      }
    }
    if (names(table->states()) != plant->states) {
      ThrowInputError(source, "table", "states " + join(names(table->states())) + " are not the plant's " + join(plant->states));
    }
    if (names(table->inputs()) != plant->inputs) {
      ThrowInputError(source, "table", "inputs " + join(names(table->inputs())) + " are not the plant's " + join(plant->inputs));
    }
    c->nonlinear = std::move(plant);
  } else {
    const LpvProblem problem = ParseProblem(text, model_file);
    if (problem.model.scheduling() != LpvModel::Scheduling::kParameters || problem.model.parameters().empty()) {
      ThrowInputError(source, "model", "must be scheduled by parameters (not a polytope, not parameterless)",
                      c->model_path);
    }
    if (!problem.model.has_bu()) ThrowInputError(source, "model", "has no control input matrix Bu", c->model_path);
    CheckTableMatchesModel(*table, problem.model, c->model_path);
    c->model = std::make_shared<const LpvModel>(problem.model);
  }
  if (table->references().size() > 1) {
    ThrowInputError(source, "table", "has more than one reference input (a campaign tracks one state)",
                    std::to_string(table->references().size()));
  }
  c->table = std::move(table);
  const std::size_t n = c->table->states().size();
  if (doc.contains("tracked_state")) {
    c->tracked_state = Count(doc.at("tracked_state"), source, "tracked_state", std::int64_t{1} << 53);
    if (c->tracked_state >= n) {
      ThrowInputError(source, "tracked_state", "must be a state index in 0.." + std::to_string(n - 1),
                      internal::QuoteJson(doc.at("tracked_state")));
    }
  }
  if (doc.contains("conditioner")) {
    const Json& k = doc.at("conditioner");
    AllowKeys(k, {"tau", "rate_limit"}, source, "conditioner");
    if (k.contains("tau")) c->schedule_tau = Finite(k.at("tau"), source, "conditioner.tau");
    if (!(c->schedule_tau > 0.0)) ThrowInputError(source, "conditioner.tau", "must be > 0");
    if (k.contains("rate_limit")) {
      c->schedule_rate_limit = Finite(k.at("rate_limit"), source, "conditioner.rate_limit");
      if (!(*c->schedule_rate_limit > 0.0)) ThrowInputError(source, "conditioner.rate_limit", "must be > 0");
    }
  }
}

CampaignFault::Kind FaultKind(const std::string& kind, const std::string& source, const std::string& field) {
  static const std::map<std::string, CampaignFault::Kind> kinds = {
      {"schedule_dropout", CampaignFault::Kind::kScheduleDropout},
      {"schedule_stuck", CampaignFault::Kind::kScheduleStuck},
      {"position_bias", CampaignFault::Kind::kPositionBias},
      {"rate_sensor_stuck", CampaignFault::Kind::kRateSensorStuck},
      {"control_limit", CampaignFault::Kind::kControlLimit},
      {"latency", CampaignFault::Kind::kLatency}};
  const auto it = kinds.find(kind);
  if (it == kinds.end()) {
    ThrowInputError(source, field,
                    "unknown fault kind (schedule_dropout, schedule_stuck, position_bias, rate_sensor_stuck, "
                    "control_limit, latency)",
                    kind);
  }
  return it->second;
}

}  // namespace

const ParameterSet& PlantParameters(const Campaign& campaign) {
  if (campaign.model != nullptr) return campaign.model->parameters();
  if (campaign.nonlinear != nullptr) return campaign.nonlinear->parameters;
  throw std::logic_error("PlantParameters: a campaign of a registered plant has no plant file");
}

const std::vector<std::string>& CampaignMetricNames() {
  static const std::vector<std::string> names = {
      "rms_error",          "peak_error",         "peak_control",      "saturation_time",
      "recovery_time",      "schedule_clamped_time", "envelope_clamped_time", "rate_limited_time",
      "holding_time",       "fallback_activations", "envelope_violations"};
  return names;
}

std::uint64_t RunSeed(std::uint64_t seed, std::size_t index) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ULL * (static_cast<std::uint64_t>(index) + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

Campaign ParseCampaign(const std::string& text, const std::string& source, const std::string& base_dir) {
  const Json doc = internal::ParseOrderedJsonText(text, source);
  internal::CheckFileFormat(doc, source, "lpv-campaign/1");
  AllowKeys(doc, {"format", "name", "scenario", "nodes", "dt", "duration", "integrator", "rtol", "atol", "seed",
                  "recovery_tolerance", "criteria", "transitions", "monte_carlo", "faults", "description", "model",
                  "table", "tracked_state", "control_limit", "conditioner"},
            source, "");
  Campaign c;
  c.source = source;
  if (!doc.contains("name") || !doc.at("name").is_string() || doc.at("name").get<std::string>().empty()) {
    ThrowInputError(source, "name", "is required (a non-empty string)");
  }
  c.name = doc.at("name").get<std::string>();
  c.scenario = doc.contains("scenario") ? internal::ReadString(doc.at("scenario"), source, "scenario") : "lesson";
  // A registered plant (campaign_plant.h), or "model": a model file and a gain table.
  const RegisteredCampaignPlant* plant = c.scenario == "model" ? nullptr : FindCampaignPlant(c.scenario);
  if (c.scenario != "model" && plant == nullptr) {
    std::string known;
    for (const std::string& name : CampaignPlantNames()) known += "\"" + name + "\", ";
    ThrowInputError(source, "scenario",
                    "must be " + known + "a plant registered in this program, or \"model\" (a model file and a gain table)",
                    c.scenario);
  }
  const bool registered = plant != nullptr;
  double control_limit = registered ? plant->control_limit : std::numeric_limits<double>::infinity();
  if (registered) {
    for (const char* key : {"model", "table", "tracked_state", "control_limit", "conditioner"}) {
      if (doc.contains(key)) ThrowInputError(source, key, "is for scenario \"model\" only");
    }
  } else {
    if (doc.contains("nodes")) ThrowInputError(source, "nodes", "is for a registered plant's scenario only (a model scenario gives its table)");
    ParseModelScenario(doc, source, base_dir, &c);
    control_limit = std::numeric_limits<double>::infinity();
    if (doc.contains("control_limit")) {
      control_limit = Finite(doc.at("control_limit"), source, "control_limit");
      if (!(control_limit > 0.0)) ThrowInputError(source, "control_limit", "must be > 0");
    }
  }
  const std::size_t n_states = registered ? plant->states : c.table->states().size();
  if (registered) c.nodes = plant->default_nodes;
  if (doc.contains("nodes")) {
    c.nodes.clear();
    const Json& nodes = internal::RequireList(doc.at("nodes"), source, "nodes");
    for (std::size_t k = 0; k < nodes.size(); ++k) {
      c.nodes.push_back(Finite(nodes[k], source, "nodes[" + std::to_string(k) + "]"));
    }
    plant->validate_nodes(c.nodes, source + ": nodes");
  }
  if (doc.contains("dt")) c.dt = Finite(doc.at("dt"), source, "dt");
  if (doc.contains("duration")) c.duration = Finite(doc.at("duration"), source, "duration");
  if (!(c.dt > 0.0) || !(c.duration >= c.dt)) ThrowInputError(source, "dt", "need dt > 0 and duration >= dt");
  // The simulator's limit (SimulationOptions::IsValid), here so that lpv
  // validate refuses the file, not the first run.
  if (c.duration / c.dt > 1e9) {
    ThrowInputError(source, "dt", "with duration " + FormatNumber(c.duration) + " s gives more than 1e9 samples per run",
                    FormatNumber(c.dt));
  }
  c.integrator = doc.contains("integrator") ? internal::ReadString(doc.at("integrator"), source, "integrator") : "cvode";
  if (c.integrator != "cvode" && c.integrator != "rk4") ThrowInputError(source, "integrator", "must be cvode or rk4", c.integrator);
  // CVODE's ranges (CvodeOptions::IsValid), checked here so that the file
  // and the field are named before any run.
  if (doc.contains("rtol")) {
    c.rtol = Finite(doc.at("rtol"), source, "rtol");
    if (!(c.rtol > 0.0 && c.rtol < 1.0)) ThrowInputError(source, "rtol", "must be > 0 and < 1", FormatNumber(c.rtol));
  }
  if (doc.contains("atol")) {
    c.atol = Finite(doc.at("atol"), source, "atol");
    if (!(c.atol > 0.0)) ThrowInputError(source, "atol", "must be > 0", FormatNumber(c.atol));
  }
  if (doc.contains("seed")) c.seed = Count(doc.at("seed"), source, "seed", std::int64_t{1} << 53);
  if (doc.contains("recovery_tolerance")) {
    c.recovery_tolerance = Finite(doc.at("recovery_tolerance"), source, "recovery_tolerance");
    if (!(c.recovery_tolerance > 0.0)) ThrowInputError(source, "recovery_tolerance", "must be > 0");
  }
  if (doc.contains("criteria")) {
    const std::vector<std::string>& names = CampaignMetricNames();
    AllowKeys(doc.at("criteria"), std::set<std::string>(names.begin(), names.end()), source, "criteria");
    // Upper limits on metrics that are never negative: a negative one would
    // fail every run.
    for (const auto& [key, value] : doc.at("criteria").items()) {
      const double limit = Finite(value, source, "criteria." + key);
      if (limit < 0.0) {
        ThrowInputError(source, "criteria." + key, "must be >= 0 (an upper limit on a metric that is never negative)",
                        FormatNumber(limit));
      }
      c.criteria[key] = limit;
    }
  }
  auto add = [&](CampaignRun run) {
    if (run.kind != "fault" || run.faults.empty() || run.faults[0].kind != CampaignFault::Kind::kControlLimit) {
      run.control_limit = control_limit;
    }
    run.index = c.runs.size();
    run.seed = RunSeed(c.seed, run.index);
    c.runs.push_back(std::move(run));
  };
  Signals first = ParseSignals(Json::object(), c, source, "defaults", RunSeed(c.seed, 1u << 30));
  if (doc.contains("transitions")) {
    const Json& list = doc.at("transitions");
    internal::RequireList(list, source, "transitions");
    for (std::size_t k = 0; k < list.size(); ++k) {
      const std::string field = "transitions[" + std::to_string(k) + "]";
      AllowKeys(list[k], {"name", "schedule", "reference", "disturbance"}, source, field);
      CampaignRun run;
      run.kind = "transition";
      run.name = list[k].contains("name") ? internal::ReadString(list[k].at("name"), source, field + ".name")
                                          : "transition " + std::to_string(k + 1);
      const Signals s = ParseSignals(list[k], c, source, field, RunSeed(c.seed, c.runs.size()));
      run.schedule = s.schedule;
      run.reference = s.reference;
      run.disturbance = s.disturbance;
      if (k == 0) first = s;
      add(std::move(run));
    }
  }
  if (doc.contains("monte_carlo")) {
    const Json& mc = doc.at("monte_carlo");
    AllowKeys(mc, {"runs", "schedule", "reference", "disturbance", "uncertainty", "sensor_bias", "sensor_noise",
                   "delay_samples", "actuator_tau"},
              source, "monte_carlo");
    const std::size_t n = mc.contains("runs") ? Count(mc.at("runs"), source, "monte_carlo.runs", 1000000) : 0;
    std::pair<double, double> ua{1, 1}, ub{1, 1}, ug{1, 1}, bias{0, 0}, delay{0, 0}, tau{0, 0};
    std::vector<std::pair<double, double>> constants;  // a nonlinear file's, in its order
    if (c.nonlinear != nullptr) constants.assign(c.nonlinear->constant_names.size(), {1.0, 1.0});
    if (mc.contains("uncertainty")) {
      const Json& u = mc.at("uncertainty");
      if (registered) {
        const std::vector<std::string>& keys = plant->uncertainty_factors;
        AllowKeys(u, std::set<std::string>(keys.begin(), keys.end()), source, "monte_carlo.uncertainty");
        std::pair<double, double>* factors[3] = {&ua, &ub, &ug};
        for (std::size_t i = 0; i < keys.size(); ++i) {
          const std::string field = "monte_carlo.uncertainty." + keys[i];
          if (u.contains(keys[i])) *factors[i] = Range(u.at(keys[i]), source, field);
          if (plant->last_factor_is_input_gain && i + 1 == keys.size() && factors[i]->first <= 0.0) {
            ThrowInputError(source, field, "factors must be > 0 (the input must keep its sign)");
          }
        }
      } else if (c.nonlinear != nullptr) {
        const std::vector<std::string>& names = c.nonlinear->constant_names;
        AllowKeys(u, std::set<std::string>(names.begin(), names.end()), source, "monte_carlo.uncertainty");
        for (std::size_t i = 0; i < names.size(); ++i) {
          if (u.contains(names[i])) constants[i] = Range(u.at(names[i]), source, "monte_carlo.uncertainty." + names[i]);
        }
      } else {
        AllowKeys(u, {"A", "Bu"}, source, "monte_carlo.uncertainty");
        if (u.contains("A")) ua = Range(u.at("A"), source, "monte_carlo.uncertainty.A");
        if (u.contains("Bu")) ug = Range(u.at("Bu"), source, "monte_carlo.uncertainty.Bu");
        if (ug.first <= 0.0) ThrowInputError(source, "monte_carlo.uncertainty.Bu", "factors must be > 0 (the inputs must keep their signs)");
      }
    }
    if (mc.contains("sensor_bias")) bias = Range(mc.at("sensor_bias"), source, "monte_carlo.sensor_bias");
    if (mc.contains("delay_samples")) delay = Range(mc.at("delay_samples"), source, "monte_carlo.delay_samples");
    if (mc.contains("actuator_tau")) tau = Range(mc.at("actuator_tau"), source, "monte_carlo.actuator_tau");
    const double noise = mc.contains("sensor_noise") ? Finite(mc.at("sensor_noise"), source, "monte_carlo.sensor_noise") : 0.0;
    if (noise < 0.0) ThrowInputError(source, "monte_carlo.sensor_noise", "must be >= 0");
    if (delay.first < 0 || delay.first != std::floor(delay.first) || delay.second != std::floor(delay.second) || delay.second > 1000) {
      ThrowInputError(source, "monte_carlo.delay_samples", "must be integers in 0..1000");
    }
    if (tau.first < 0.0) ThrowInputError(source, "monte_carlo.actuator_tau", "must be >= 0");
    for (std::size_t k = 0; k < n; ++k) {
      CampaignRun run;
      run.kind = "monte_carlo";
      run.name = "monte carlo " + std::to_string(k + 1);
      const std::uint64_t seed = RunSeed(c.seed, c.runs.size());
      const Signals s = ParseSignals(mc, c, source, "monte_carlo", seed);
      run.schedule = s.schedule;
      run.reference = s.reference;
      run.disturbance = s.disturbance;
      std::mt19937_64 rng(seed ^ 0xA5A5A5A5ULL);
      // The same draws in the same order for both scenarios: a model's
      // factors on A and Bu take the places of a registered plant's first and last.
      run.scale_a = Draw(rng, ua);
      run.scale_b = Draw(rng, ub);
      run.scale_g = Draw(rng, ug);
      if (!registered) {
        run.scale_A = run.scale_a;
        run.scale_Bu = run.scale_g;
        run.scale_a = run.scale_b = run.scale_g = 1.0;
      }
      run.sensor_bias = Draw(rng, bias);
      run.sensor_noise = noise;
      run.delay_samples = static_cast<int>(std::floor(Draw(rng, {delay.first, delay.second + 1.0 - 1e-12})));
      run.actuator_tau = Draw(rng, tau);
      for (const std::pair<double, double>& r : constants) run.constant_scale.push_back(Draw(rng, r));
      add(std::move(run));
    }
  }
  if (doc.contains("faults")) {
    const Json& list = doc.at("faults");
    internal::RequireList(list, source, "faults");
    for (std::size_t k = 0; k < list.size(); ++k) {
      const std::string field = "faults[" + std::to_string(k) + "]";
      AllowKeys(list[k], {"name", "kind", "start", "duration", "value", "state"}, source, field);
      const std::string kind = internal::ReadString(internal::RequireKey(list[k], "kind", source, field), source,
                                                    field + ".kind");
      CampaignFault f;
      f.kind = FaultKind(kind, source, field + ".kind");
      f.start = list[k].contains("start") ? Finite(list[k].at("start"), source, field + ".start") : 0.0;
      f.duration = list[k].contains("duration") ? Finite(list[k].at("duration"), source, field + ".duration")
                                                : std::numeric_limits<double>::infinity();
      f.value = list[k].contains("value") ? Finite(list[k].at("value"), source, field + ".value") : 0.0;
      if (f.duration < 0.0 || f.start < 0.0) ThrowInputError(source, field, "start and duration must be >= 0");
      const bool sensor_fault =
          f.kind == CampaignFault::Kind::kPositionBias || f.kind == CampaignFault::Kind::kRateSensorStuck;
      f.state = f.kind == CampaignFault::Kind::kRateSensorStuck ? 1 : 0;
      if (list[k].contains("state")) {
        if (!sensor_fault) {
          ThrowInputError(source, field + ".state", "is for the sensor faults position_bias and rate_sensor_stuck only");
        }
        f.state = Count(list[k].at("state"), source, field + ".state", std::int64_t{1} << 53);
        if (f.state > n_states) f.state = n_states;
      }
      if (sensor_fault && f.state >= n_states) {
        ThrowInputError(source, field + ".state",
                        "must be a state index in 0.." + std::to_string(n_states - 1) +
                            (list[k].contains("state") ? "" : " (the default for this kind is 1: give \"state\")"));
      }
      CampaignRun run;
      run.kind = "fault";
      run.name = list[k].contains("name") ? internal::ReadString(list[k].at("name"), source, field + ".name") : kind;
      run.schedule = first.schedule;
      run.reference = first.reference;
      run.disturbance = first.disturbance;
      if (f.kind == CampaignFault::Kind::kControlLimit) {
        if (!(f.value > 0.0)) ThrowInputError(source, field + ".value", "a control limit must be > 0");
        run.control_limit = f.value;
      }
      if (f.kind == CampaignFault::Kind::kLatency) {
        if (f.value < 0 || f.value != std::floor(f.value) || f.value > 1000) {
          ThrowInputError(source, field + ".value", "latency is a whole number of samples in 0..1000");
        }
        run.delay_samples = static_cast<int>(f.value);
      }
      run.faults.push_back(f);
      add(std::move(run));
    }
  }
  if (c.runs.empty()) ThrowInputError(source, "", "the campaign has no runs (transitions, monte_carlo or faults)");
  return c;
}

Campaign LoadCampaign(const std::string& path) {
  return ParseCampaign(ReadInputFile(path, "campaign file"), path, std::filesystem::path(path).parent_path().string());
}

}  // namespace lpv
