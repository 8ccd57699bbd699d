// `lpv campaign FILE [--threads N] [--shard i/N] [--out RESULTS.json]
//  [--csv FILE] [--json]`: runs a verification campaign (lpv-campaign/1,
// lpv/campaign/campaign.h) of the lesson's loop or of a model file with a
// gain table, or the shard i of N of it
// (the runs whose index is i mod N), on N threads (default: the machine's
// cores), prints the summary table, and writes the results document (for
// `lpv campaign merge`) and the per-run CSV.
// `lpv campaign merge RESULTS.json... [--out FILE] [--csv FILE] [--json]`
// joins the results of every shard (each run exactly once).
// Exit status 0 whether runs pass or fail; 2 for bad usage or input.
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "lpv/campaign/campaign_runner.h"
#include "lpv/cli/commands.h"
#include "lpv/cli/option_parser.h"
#include "lpv/cli/output_path.h"
#include "lpv/core/internal/json_text.h"
#include "lpv/core/error.h"
#include "lpv/core/input_file.h"

namespace lpv::cli {

namespace {

const std::string& Usage() {
  static const std::string usage = UsageText(Command("campaign"));
  return usage;
}

void WriteJson(const std::string& path, const nlohmann::json& doc) {
  std::ofstream out(path);
  if (!out) ThrowInputError(path, "--out", "cannot be written");
  out << doc.dump(1) << "\n";
  if (!out) ThrowInputError(path, "--out", "write failed");
}

std::pair<std::size_t, std::size_t> ParseShard(const std::string& text) {
  const std::size_t slash = text.find('/');
  try {
    if (slash == std::string::npos) throw std::invalid_argument("no slash");
    std::size_t used = 0;
    const long i = std::stol(text.substr(0, slash), &used);
    if (used != slash) throw std::invalid_argument("i");
    const std::string rest = text.substr(slash + 1);
    const long n = std::stol(rest, &used);
    if (used != rest.size() || i < 0 || n < 1 || i >= n) throw std::invalid_argument("range");
    return {static_cast<std::size_t>(i), static_cast<std::size_t>(n)};
  } catch (const std::exception&) {
    throw UsageError{"--shard must be i/N with 0 <= i < N (got '" + text + "')\n" + Usage()};
  }
}

int Report(const ParsedOptions& parsed, const std::string& name, const std::vector<CampaignResult>& results,
           const nlohmann::json& document) {
  if (auto out = parsed.Text("--out")) WriteJson(*out, document);
  if (auto csv = parsed.Text("--csv")) WriteResultsCsv(*csv, results);
  if (parsed.Flag("--json")) {
    std::cout << document.dump() << "\n";
  } else {
    PrintSummary(std::cout, name, results);
  }
  return 0;
}

}  // namespace

int RunCampaignCommand(const Args& args) {
  const ParsedOptions parsed(args, Command("campaign"));
  CheckOutputOptions(parsed, {"--out", "--csv"});
  if (parsed.positional().empty()) throw UsageError{Usage()};
  if (parsed.positional()[0] == "merge") {
    if (parsed.positional().size() < 2) throw UsageError{"merge needs at least one results file\n" + Usage()};
    if (parsed.Has("--threads") || parsed.Has("--shard")) throw UsageError{"merge takes no --threads or --shard\n" + Usage()};
    std::vector<nlohmann::json> docs;
    std::vector<std::string> sources(parsed.positional().begin() + 1, parsed.positional().end());
    for (const std::string& path : sources) {
      try {
        docs.push_back(internal::ParseJsonText(ReadInputFile(path, "campaign results"), path));
      } catch (const nlohmann::json::exception& e) {
        ThrowInputError(path, "", std::string("not valid JSON: ") + e.what());
      }
    }
    const MergedResults merged = MergeResults(docs, sources);
    nlohmann::json runs = nlohmann::json::array();
    for (const CampaignResult& r : merged.results) runs.push_back(ResultJson(r));
    const nlohmann::json doc = {{"format", "lpv-campaign-results/1"}, {"campaign", merged.campaign},
                                {"runs_total", merged.runs},          {"criteria", merged.criteria},
                                {"shard", {0, 1}},                    {"runs", runs}};
    return Report(parsed, merged.campaign, merged.results, doc);
  }
  parsed.RequirePositional(1, "FILE");
  CampaignRunOptions options;
  options.progress = StderrProgress(parsed, "campaign");
  options.threads = static_cast<std::size_t>(
      parsed.Integer("--threads").value_or(std::max(1u, std::thread::hardware_concurrency())));
  if (auto shard = parsed.Text("--shard")) std::tie(options.shard, options.shards) = ParseShard(*shard);
  const Campaign campaign = LoadCampaign(parsed.positional()[0]);
  const std::vector<CampaignResult> results = RunCampaign(campaign, options);
  return Report(parsed, campaign.name, results, ResultsDocument(campaign, results, options.shard, options.shards));
}

}  // namespace lpv::cli
