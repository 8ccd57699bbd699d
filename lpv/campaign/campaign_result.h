// Results of campaign runs: the metrics of §9.3 per run, pass/fail against
// the campaign's criteria, the summary table, CSV and the JSON used to merge
// shards.
#ifndef LPV_CAMPAIGN_CAMPAIGN_RESULT_H_
#define LPV_CAMPAIGN_CAMPAIGN_RESULT_H_

#include <map>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "lpv/campaign/campaign.h"

namespace lpv {

/// Metrics of one run (names as in CampaignMetricNames()).
struct CampaignMetrics {
  double rms_error = 0.0;              ///< e_RMS (position units)
  double peak_error = 0.0;             ///< e_max
  double peak_control = 0.0;           ///< u_max (applied)
  double saturation_time = 0.0;        ///< [s] at the control limit
  /// [s] the longest time, after a reference or disturbance event or a
  /// fault's start or end, until |e| enters the recovery band for good
  /// within the event's window (up to the next event, or the end of the
  /// run): the first sample time after the last one outside the band; the
  /// whole window when |e| is still outside at the window's last sample.
  double recovery_time = 0.0;
  double schedule_clamped_time = 0.0;  ///< [s] schedule clamped to the table
  double envelope_clamped_time = 0.0;  ///< [s] conditioned schedule clamped to the envelope
  double rate_limited_time = 0.0;      ///< [s] conditioner rate limit active
  double holding_time = 0.0;           ///< [s] last valid schedule held (fallback)
  double fallback_activations = 0;     ///< times the conditioner started holding
  double envelope_violations = 0;      ///< samples whose raw schedule left the envelope

  /// The metric `name` (std::invalid_argument for another name).
  double Value(const std::string& name) const;
};

struct CampaignResult {
  std::size_t index = 0;
  std::string name;
  std::string kind;
  bool completed = true;  ///< false: the integration failed (the run fails)
  std::string status;     ///< "completed" or the integration status
  CampaignMetrics metrics;
  bool passed = true;
  std::vector<std::string> failures;  ///< "metric value > limit" per failed criterion
};

/// Sets passed / failures from the criteria.
void Judge(const std::map<std::string, double>& criteria, CampaignResult* result);

nlohmann::json ResultJson(const CampaignResult& result);
/// Throws InputError (source `source`, field `field` and below: "runs[3].index")
/// for a malformed entry.
CampaignResult ResultFromJson(const nlohmann::json& j, const std::string& source, const std::string& field = "runs");

/// The results document of a campaign (or shard): format
/// "lpv-campaign-results/1", the campaign's name, run count, the shard,
/// and the runs in index order.
nlohmann::json ResultsDocument(const Campaign& campaign, const std::vector<CampaignResult>& results, std::size_t shard,
                               std::size_t shards);

/// Merges results documents of the same campaign (same name and run
/// count): every run must appear exactly once across them (InputError
/// naming the missing or duplicated run otherwise). Returns the runs in
/// index order, plus the campaign's name and criteria.
struct MergedResults {
  std::string campaign;
  std::size_t runs = 0;
  std::map<std::string, double> criteria;
  std::vector<CampaignResult> results;
};
MergedResults MergeResults(const std::vector<nlohmann::json>& documents, const std::vector<std::string>& sources);

/// A table with one line per kind (runs, passed, worst of each metric) and
/// one per failed run.
void PrintSummary(std::ostream& out, const std::string& campaign, const std::vector<CampaignResult>& results);
/// Per-run CSV: index,name,kind,passed,status, then the metrics.
void WriteResultsCsv(const std::string& path, const std::vector<CampaignResult>& results);

}  // namespace lpv

#endif  // LPV_CAMPAIGN_CAMPAIGN_RESULT_H_
