#include "lpv/campaign/campaign_result.h"

#include <algorithm>
#include <fstream>
#include <iomanip>
#include <set>
#include <sstream>
#include <stdexcept>

#include "lpv/core/error.h"
#include "lpv/core/internal/file_format.h"
#include "lpv/core/internal/json_keys.h"
#include "lpv/core/internal/json_values.h"
#include "lpv/core/text_table.h"

namespace lpv {

double CampaignMetrics::Value(const std::string& name) const {
  if (name == "rms_error") return rms_error;
  if (name == "peak_error") return peak_error;
  if (name == "peak_control") return peak_control;
  if (name == "saturation_time") return saturation_time;
  if (name == "recovery_time") return recovery_time;
  if (name == "schedule_clamped_time") return schedule_clamped_time;
  if (name == "envelope_clamped_time") return envelope_clamped_time;
  if (name == "rate_limited_time") return rate_limited_time;
  if (name == "holding_time") return holding_time;
  if (name == "fallback_activations") return fallback_activations;
  if (name == "envelope_violations") return envelope_violations;
  throw std::invalid_argument("unknown campaign metric " + name);
}

void Judge(const std::map<std::string, double>& criteria, CampaignResult* r) {
  r->failures.clear();
  if (!r->completed) r->failures.push_back("simulation " + r->status);
  for (const auto& [name, limit] : criteria) {
    const double v = r->metrics.Value(name);
    if (!(v <= limit)) {
      std::ostringstream s;
      s << name << " " << v << " > " << limit;
      r->failures.push_back(s.str());
    }
  }
  r->passed = r->failures.empty();
}

namespace {

// Largest run count or index a results document may hold (a double is exact
// up to 2^53).
constexpr std::int64_t kMaxRuns = std::int64_t{1} << 53;

}  // namespace

nlohmann::json ResultJson(const CampaignResult& r) {
  nlohmann::json metrics;
  for (const std::string& name : CampaignMetricNames()) metrics[name] = r.metrics.Value(name);
  return {{"index", r.index}, {"name", r.name}, {"kind", r.kind}, {"completed", r.completed}, {"status", r.status},
          {"passed", r.passed}, {"failures", r.failures}, {"metrics", metrics}};
}

CampaignResult ResultFromJson(const nlohmann::json& j, const std::string& source, const std::string& field) {
  CampaignResult r;
  internal::RequireObject(j, source, field);
  const auto key = [&](const char* name) -> const nlohmann::json& {
    return internal::RequireKey(j, name, source, field);
  };
  const auto path = [&](const std::string& name) { return field + "." + name; };
  r.index = static_cast<std::size_t>(internal::ReadInteger(key("index"), source, path("index"), 0, kMaxRuns));
  r.name = internal::ReadString(key("name"), source, path("name"));
  r.kind = internal::ReadString(key("kind"), source, path("kind"));
  r.completed = internal::ReadBool(key("completed"), source, path("completed"));
  r.status = internal::ReadString(key("status"), source, path("status"));
  r.passed = internal::ReadBool(key("passed"), source, path("passed"));
  const nlohmann::json& failures = internal::RequireList(key("failures"), source, path("failures"));
  for (std::size_t k = 0; k < failures.size(); ++k) {
    r.failures.push_back(internal::ReadString(failures[k], source, path("failures[" + std::to_string(k) + "]")));
  }
  const std::string metrics_field = path("metrics");
  const nlohmann::json& m = internal::RequireObject(key("metrics"), source, metrics_field);
  // Metrics are what a run measured: any finite number (no magnitude limit,
  // a diverging run's peak may be huge).
  const auto metric = [&](const char* name) {
    const nlohmann::json& v = internal::RequireKey(m, name, source, metrics_field);
    if (!v.is_number()) {
      ThrowInputError(source, metrics_field + "." + name, "expected a number, not " + internal::JsonKind(v),
                      internal::QuoteJson(v));
    }
    return v.get<double>();
  };
  CampaignMetrics& x = r.metrics;
  x.rms_error = metric("rms_error");
  x.peak_error = metric("peak_error");
  x.peak_control = metric("peak_control");
  x.saturation_time = metric("saturation_time");
  x.recovery_time = metric("recovery_time");
  x.schedule_clamped_time = metric("schedule_clamped_time");
  x.envelope_clamped_time = metric("envelope_clamped_time");
  x.rate_limited_time = metric("rate_limited_time");
  x.holding_time = metric("holding_time");
  x.fallback_activations = metric("fallback_activations");
  x.envelope_violations = metric("envelope_violations");
  return r;
}

nlohmann::json ResultsDocument(const Campaign& c, const std::vector<CampaignResult>& results, std::size_t shard,
                               std::size_t shards) {
  nlohmann::json runs = nlohmann::json::array();
  for (const CampaignResult& r : results) runs.push_back(ResultJson(r));
  return {{"format", "lpv-campaign-results/1"}, {"campaign", c.name}, {"runs_total", c.runs.size()},
          {"criteria", c.criteria}, {"shard", {shard, shards}}, {"runs", runs}};
}

// The pass criteria of a results document: as in a campaign (metric names,
// numbers >= 0).
std::map<std::string, double> CriteriaFromJson(const nlohmann::json& j, const std::string& source) {
  const std::vector<std::string>& names = CampaignMetricNames();
  internal::RequireObject(j, source, "criteria");
  internal::RejectUnknownKeys(j, source, "criteria", std::set<std::string>(names.begin(), names.end()));
  std::map<std::string, double> criteria;
  for (const auto& [key, value] : j.items()) {
    const double limit = internal::ReadNumber(value, source, "criteria." + key);
    if (limit < 0.0) ThrowInputError(source, "criteria." + key, "must be >= 0", FormatNumber(limit));
    criteria[key] = limit;
  }
  return criteria;
}

MergedResults MergeResults(const std::vector<nlohmann::json>& documents, const std::vector<std::string>& sources) {
  MergedResults m;
  std::set<std::size_t> seen;  // not a vector of runs_total flags: runs_total is read from a file
  for (std::size_t d = 0; d < documents.size(); ++d) {
    const nlohmann::json& doc = documents[d];
    const std::string& source = sources[d];
    internal::CheckFileFormat(doc, source, "lpv-campaign-results/1");
    const std::string name = doc.contains("campaign") ? internal::ReadString(doc.at("campaign"), source, "campaign") : "";
    const std::size_t total =
        doc.contains("runs_total")
            ? static_cast<std::size_t>(internal::ReadInteger(doc.at("runs_total"), source, "runs_total", 0, kMaxRuns))
            : 0;
    const std::map<std::string, double> criteria =
        doc.contains("criteria") ? CriteriaFromJson(doc.at("criteria"), source) : std::map<std::string, double>{};
    if (d == 0) {
      m.campaign = name;
      m.runs = total;
      m.criteria = criteria;
    } else if (name != m.campaign || total != m.runs) {
      ThrowInputError(source, "campaign", "belongs to another campaign ('" + name + "', " + std::to_string(total) +
                                              " runs) than '" + m.campaign + "'");
    }
    const nlohmann::json& runs = internal::RequireList(internal::RequireKey(doc, "runs", source, ""), source, "runs");
    for (std::size_t k = 0; k < runs.size(); ++k) {
      const std::string field = "runs[" + std::to_string(k) + "]";
      CampaignResult r = ResultFromJson(runs[k], source, field);
      if (r.index >= m.runs) {
        ThrowInputError(source, field + ".index",
                        "run index out of range (runs_total is " + std::to_string(m.runs) + ")",
                        std::to_string(r.index));
      }
      if (!seen.insert(r.index).second) {
        ThrowInputError(source, field + ".index", "run " + std::to_string(r.index) + " appears twice");
      }
      m.results.push_back(std::move(r));
    }
  }
  // The first run index not seen, if any (seen holds indices below m.runs).
  std::size_t k = 0;
  for (const std::size_t index : seen) {
    if (index != k) break;
    ++k;
  }
  if (k < m.runs) ThrowInputError("merge", "runs", "run " + std::to_string(k) + " is missing (a shard was not given)");
  std::sort(m.results.begin(), m.results.end(),
            [](const CampaignResult& a, const CampaignResult& b) { return a.index < b.index; });
  return m;
}

void PrintSummary(std::ostream& out, const std::string& campaign, const std::vector<CampaignResult>& results) {
  out << "campaign '" << campaign << "': " << results.size() << " runs, "
      << std::count_if(results.begin(), results.end(), [](const CampaignResult& r) { return r.passed; })
      << " passed\n";
  TextTable table({"kind", "runs", "passed", "e_rms max", "e_max max", "u_max max", "sat [s]", "recovery [s]", "hold [s]",
                   "fallbacks"});
  for (const char* kind : {"transition", "monte_carlo", "fault"}) {
    std::size_t n = 0, passed = 0;
    CampaignMetrics worst;
    for (const CampaignResult& r : results) {
      if (r.kind != kind) continue;
      ++n;
      passed += r.passed ? 1 : 0;
      worst.rms_error = std::max(worst.rms_error, r.metrics.rms_error);
      worst.peak_error = std::max(worst.peak_error, r.metrics.peak_error);
      worst.peak_control = std::max(worst.peak_control, r.metrics.peak_control);
      worst.saturation_time = std::max(worst.saturation_time, r.metrics.saturation_time);
      worst.recovery_time = std::max(worst.recovery_time, r.metrics.recovery_time);
      worst.holding_time = std::max(worst.holding_time, r.metrics.holding_time);
      worst.fallback_activations = std::max(worst.fallback_activations, r.metrics.fallback_activations);
    }
    if (n == 0) continue;
    table.AddRow({kind, std::to_string(n), std::to_string(passed), TextTable::Number(worst.rms_error, 4),
                  TextTable::Number(worst.peak_error, 4), TextTable::Number(worst.peak_control, 4),
                  TextTable::Number(worst.saturation_time, 4), TextTable::Number(worst.recovery_time, 4),
                  TextTable::Number(worst.holding_time, 4), TextTable::Number(worst.fallback_activations, 4)});
  }
  table.Print(out);
  for (const CampaignResult& r : results) {
    if (r.passed) continue;
    out << "  FAILED run " << r.index << " (" << r.name << "):";
    for (const std::string& f : r.failures) out << " " << f << ";";
    out << "\n";
  }
}

void WriteResultsCsv(const std::string& path, const std::vector<CampaignResult>& results) {
  std::ofstream out(path);
  if (!out) ThrowInputError(path, "--csv", "cannot be written");
  out << std::setprecision(12) << "index,name,kind,passed,status";
  for (const std::string& name : CampaignMetricNames()) out << "," << name;
  out << "\n";
  for (const CampaignResult& r : results) {
    std::string name = r.name;
    std::replace(name.begin(), name.end(), ',', ';');
    out << r.index << "," << name << "," << r.kind << "," << (r.passed ? 1 : 0) << "," << r.status;
    for (const std::string& m : CampaignMetricNames()) out << "," << r.metrics.Value(m);
    out << "\n";
  }
  if (!out) ThrowInputError(path, "--csv", "write failed");
}

}  // namespace lpv
