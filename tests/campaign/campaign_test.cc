// Tests of lpv/campaign: campaign files (the example in examples/lesson and
// malformed ones), time signals (rate bounds, determinism), runs identical
// whatever the thread count and sharding, faults with their expected
// effects, criteria, merge errors, and the CLI.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "lpv/campaign/campaign.h"
#include "lpv/campaign/campaign_result.h"
#include "lpv/campaign/campaign_runner.h"
#include "lpv/campaign/time_signal.h"
#include "lpv/core/error.h"
#include "tests/support/cli_runner.h"

namespace lpv {
namespace {

using nlohmann::json;

std::string Example() { return std::string(LPV_SOURCE_DIR) + "/examples/lesson/campaign.json"; }

// A short campaign (5 s at dt 0.01 with RK4: fast enough for the sanitizer build).
json Small() {
  return json::parse(R"({
    "format": "lpv-campaign/1", "name": "small", "dt": 0.01, "duration": 5, "integrator": "rk4", "seed": 9,
    "criteria": {"peak_control": 8},
    "transitions": [{"name": "ramp", "schedule": {"type": "ramp", "from": 0, "to": 1, "start": 0.5, "rate": 0.9},
                     "reference": {"type": "step", "at": 0.2, "to": 0.3}}],
    "monte_carlo": {"runs": 5, "uncertainty": {"a": [0.8, 1.2], "g": [0.9, 1.1]}, "sensor_noise": 0.001,
                    "delay_samples": [0, 3], "actuator_tau": [0, 0.05]},
    "faults": [{"name": "dropout", "kind": "schedule_dropout", "start": 1, "duration": 2},
               {"name": "limit", "kind": "control_limit", "value": 0.5}]})");
}

Campaign Parse(const json& doc) { return ParseCampaign(doc.dump(), "test campaign"); }

TEST(CampaignTest, TheExampleFileLoads) {
  const Campaign c = LoadCampaign(Example());
  EXPECT_EQ(c.runs.size(), 4u + 24u + 6u);
  EXPECT_EQ(c.integrator, "cvode");
  EXPECT_EQ(c.runs.front().kind, "transition");
  EXPECT_EQ(c.runs[4].kind, "monte_carlo");
  EXPECT_EQ(c.runs.back().kind, "fault");
  EXPECT_EQ(c.runs.back().control_limit, 1.2);
  for (std::size_t k = 0; k < c.runs.size(); ++k) {
    EXPECT_EQ(c.runs[k].index, k);
    if (k > 0) {
      EXPECT_NE(c.runs[k].seed, c.runs[k - 1].seed);
    }
  }
  // Monte Carlo draws stay in their ranges.
  for (const CampaignRun& r : c.runs) {
    if (r.kind != "monte_carlo") continue;
    EXPECT_GE(r.scale_a, 0.8);
    EXPECT_LE(r.scale_a, 1.2);
    EXPECT_GE(r.delay_samples, 0);
    EXPECT_LE(r.delay_samples, 5);
    EXPECT_LE(std::abs(r.sensor_bias), 0.01);
  }
}

TEST(CampaignTest, MalformedCampaignsNameTheField) {
  auto error = [](json doc) {
    try {
      Parse(doc);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  json d = Small();
  d["format"] = "lpv-campaign/2";
  EXPECT_NE(error(d).find("format"), std::string::npos);
  d = Small();
  d["bogus"] = 1;
  EXPECT_NE(error(d).find("bogus: unknown key"), std::string::npos);
  d = Small();
  d["faults"][0]["kind"] = "meteor";
  EXPECT_NE(error(d).find("faults[0].kind"), std::string::npos);
  d = Small();
  d["monte_carlo"]["uncertainty"]["a"] = {1.2, 0.8};
  EXPECT_NE(error(d).find("monte_carlo.uncertainty.a"), std::string::npos);
  d = Small();
  d["transitions"][0]["schedule"] = {{"type", "wobble"}};
  EXPECT_NE(error(d).find("transitions[0].schedule.type"), std::string::npos);
  d = Small();
  d["transitions"][0]["schedule"] = {{"type", "ramp"}, {"from", 0}, {"to", 1}, {"start", 0}, {"rate", 0}};
  EXPECT_NE(error(d).find("rate: must be > 0"), std::string::npos);
  d = Small();
  d["criteria"]["happiness"] = 1;
  EXPECT_NE(error(d).find("criteria.happiness"), std::string::npos);
  d = Small();
  d["integrator"] = "euler";
  EXPECT_NE(error(d).find("integrator"), std::string::npos);
  json empty = {{"format", "lpv-campaign/1"}, {"name", "none"}};
  EXPECT_NE(error(empty).find("no runs"), std::string::npos);
  EXPECT_THROW(ParseCampaign("{", "broken"), InputError);
}

// The message of the InputError that parsing `text` throws ("no error" when
// it is accepted; another exception fails the test).
std::string ErrorOfText(const std::string& text) {
  try {
    ParseCampaign(text, "bad.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(CampaignTest, WrongTypesAndRangesNameTheFieldAndTheValue) {
  const auto error = [](const std::function<void(json&)>& edit) {
    json d = Small();
    edit(d);
    return ErrorOfText(d.dump());
  };
  struct Case {
    std::function<void(json&)> edit;
    std::string expected;
  };
  const std::vector<Case> cases = {
      // Wrong types: nlohmann's type_error.302 / 305 before (exit status 1).
      {[](json& d) { d["integrator"] = 4; }, "bad.json: integrator: expected a string, not a number (got 4)"},
      {[](json& d) { d["transitions"][0]["name"] = 5; },
       "bad.json: transitions[0].name: expected a string, not a number (got 5)"},
      {[](json& d) { d["faults"] = json::array({{{"kind", "latency"}, {"name", 5}}}); },
       "bad.json: faults[0].name: expected a string, not a number (got 5)"},
      {[](json& d) { d["nodes"] = 5; }, "bad.json: nodes: expected a JSON list, not a number (got 5)"},
      {[](json& d) { d["nodes"] = "0,1"; }, "bad.json: nodes: expected a JSON list, not a string (got \"0,1\")"},
      {[](json& d) { d["nodes"] = {0.0, "1"}; }, "bad.json: nodes[1]: expected a number, not a string"},
      {[](json& d) { d["scenario"] = 1; }, "bad.json: scenario: expected a string, not a number (got 1)"},
      {[](json& d) { d["faults"][0]["kind"] = 3; }, "bad.json: faults[0].kind: expected a string"},
      {[](json& d) { d["faults"][0].erase("kind"); }, "bad.json: faults[0].kind: missing required key"},
      {[](json& d) { d["seed"] = -1; }, "bad.json: seed: expected an integer in 0..9007199254740992 (got -1)"},
      {[](json& d) { d["monte_carlo"]["runs"] = 2.5; }, "bad.json: monte_carlo.runs: expected an integer in 0..1000000"},
      // The magnitude limit of every loader (lpv/core/input_limits.h).
      {[](json& d) { d["duration"] = 1e300; }, "bad.json: duration: magnitude above 1e+100 (change the units) (got 1e+300)"},
      {[](json& d) { d["transitions"][0]["reference"]["to"] = -1e101; },
       "bad.json: transitions[0].reference.to: magnitude above 1e+100"},
      {[](json& d) { d["monte_carlo"]["sensor_bias"] = {0.0, 1e200}; },
       "bad.json: monte_carlo.sensor_bias[1]: magnitude above 1e+100"},
      // Ranges: a negative upper limit fails every run; CVODE's tolerances.
      {[](json& d) { d["criteria"]["peak_control"] = -1; },
       "bad.json: criteria.peak_control: must be >= 0 (an upper limit on a metric that is never negative) (got -1)"},
      {[](json& d) { d["rtol"] = -1e-6; }, "bad.json: rtol: must be > 0 and < 1 (got -1e-06)"},
      {[](json& d) { d["rtol"] = 1; }, "bad.json: rtol: must be > 0 and < 1 (got 1)"},
      {[](json& d) { d["atol"] = -1; }, "bad.json: atol: must be > 0 (got -1)"},
      {[](json& d) { d["duration"] = 1e7; d["dt"] = 0.001; },
       "bad.json: dt: with duration 10000000 s gives more than 1e9 samples per run (got 0.001)"},
      // Unknown keys of a time signal: a misspelt "hold" was dropped.
      {[](json& d) {
         d["transitions"][0]["schedule"] = {{"type", "reversal"}, {"from", 0}, {"to", 1}, {"start", 0.5},
                                            {"rate", 0.9}, {"hld", 1}};
       },
       "bad.json: transitions[0].schedule.hld: unknown key (allowed: from, hold, rate, start, to, type) (got \"hld\")"},
      {[](json& d) { d["transitions"][0]["reference"]["value"] = 1; },
       "bad.json: transitions[0].reference.value: unknown key (allowed: at, from, to, type)"},
      {[](json& d) {
         d["transitions"][0]["disturbance"] = {{"type", "sum"}, {"terms", {{{"type", "constant"}, {"valu", 1}}}}};
       },
       "bad.json: transitions[0].disturbance.terms[0].valu: unknown key (allowed: type, value)"},
      {[](json& d) { d["transitions"][0]["disturbance"] = {{"type", "sum"}, {"terms", 1}}; },
       "bad.json: transitions[0].disturbance.terms: expected a JSON list"},
      // The other campaign objects list their keys too.
      {[](json& d) { d["monte_carlo"]["count"] = 3; }, "bad.json: monte_carlo.count: unknown key (allowed: actuator_tau,"},
  };
  for (const Case& c : cases) {
    const std::string message = error(c.edit);
    EXPECT_NE(message.find(c.expected), std::string::npos) << "expected: " << c.expected << "\n     got: " << message;
  }
  // Integral doubles are integers; zero limits and tolerances inside CVODE's
  // range load.
  EXPECT_EQ(error([](json& d) { d["seed"] = 9.0; d["monte_carlo"]["runs"] = 2.0; }), "no error");
  EXPECT_EQ(error([](json& d) { d["criteria"]["peak_control"] = 0; d["rtol"] = 1e-6; d["atol"] = 1e-9; }),
            "no error");
  // A key given twice (the last one was kept).
  const std::string text = Small().dump();
  const std::size_t open = text.find('{');
  EXPECT_NE(ErrorOfText(text.substr(0, open + 1) + "\"duration\": 1000," + text.substr(open + 1))
                .find("bad.json: duration: duplicate key in a JSON object (got \"duration\")"),
            std::string::npos);
  // Through the CLI: exit status 2, the file and the field named.
  const std::string file = testing_support::ScratchPath("bad_integrator.json");
  testing_support::WriteTextFile(
      file, R"({"format":"lpv-campaign/1","name":"m","integrator":4,"transitions":[{}]})");
  for (const char* command : {"validate ", "campaign "}) {
    const auto r = testing_support::RunLpv(command + file);
    EXPECT_EQ(r.status, 2) << command << r.err;
    EXPECT_NE(r.err.find(file + ": integrator: expected a string, not a number (got 4)"), std::string::npos) << r.err;
  }
}

TEST(CampaignTest, EveryTimeSignalOfTheRepositoryHasOnlyKnownKeys) {
  // Unknown keys of signal objects are refused now: every campaign under
  // problems/ and examples/ still loads.
  int campaigns = 0;
  for (const char* dir : {"/problems", "/examples"}) {
    for (const auto& entry : std::filesystem::recursive_directory_iterator(std::string(LPV_SOURCE_DIR) + dir)) {
      if (entry.path().extension() != ".json") continue;
      const std::string text = testing_support::ReadTextFile(entry.path().string());
      if (text.find("\"lpv-campaign/1\"") == std::string::npos) continue;
      ++campaigns;
      EXPECT_NO_THROW(LoadCampaign(entry.path().string())) << entry.path();
    }
  }
  EXPECT_GE(campaigns, 3);
}

TEST(CampaignTest, MalformedResultsAreInputErrorsNamingTheField) {
  const json good = {{"format", "lpv-campaign-results/1"}, {"campaign", "m"}, {"runs_total", 0},
                     {"criteria", json::object()}, {"runs", json::array()}};
  const auto error = [&](const std::function<void(json&)>& edit) {
    json d = good;
    edit(d);
    try {
      MergeResults({d}, {"results.json"});
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(error([](json&) {}), "no error");
  // A document of one run (as lpv writes it); returns the run.
  const auto one_run = [](json& d) -> json& {
    d["runs_total"] = 1;
    d["runs"] = json::array({ResultJson(CampaignResult{})});
    return d["runs"][0];
  };
  EXPECT_EQ(error([&](json& d) { one_run(d); }), "no error");
  struct Case {
    std::function<void(json&)> edit;
    std::string expected;
  };
  const std::vector<Case> cases = {
      {[](json& d) { d.erase("runs"); }, "results.json: runs: missing required key"},  // out_of_range.403
      {[](json& d) { d["runs"] = 1; }, "results.json: runs: expected a JSON list, not a number (got 1)"},
      {[](json& d) { d["campaign"] = 5; }, "results.json: campaign: expected a string, not a number (got 5)"},
      {[](json& d) { d["runs_total"] = -1; },  // "cannot create std::vector larger than max_size()"
       "results.json: runs_total: expected an integer in 0..9007199254740992 (got -1)"},
      {[](json& d) { d["runs_total"] = "2"; },
       "results.json: runs_total: expected an integer in 0..9007199254740992, not a string (got \"2\")"},
      {[](json& d) { d["criteria"] = {{"foo", "x"}}; }, "results.json: criteria.foo: unknown key (allowed: "},
      {[](json& d) { d["criteria"] = {{"rms_error", "x"}}; },
       "results.json: criteria.rms_error: expected a number, not a string (got \"x\")"},
      {[](json& d) { d["criteria"] = 1; }, "results.json: criteria: expected a JSON object"},
      {[](json& d) { d["runs"] = json::array({{{"index", -1}}}); },
       "results.json: runs[0].index: expected an integer in 0..9007199254740992 (got -1)"},
      {[](json& d) { d["runs"] = json::array({1}); }, "results.json: runs[0]: expected a JSON object"},
      // Every key of a run, by type.
      {[&](json& d) { one_run(d)["metrics"].erase("rms_error"); },
       "results.json: runs[0].metrics.rms_error: missing required key"},
      {[&](json& d) { one_run(d)["passed"] = 1; },
       "results.json: runs[0].passed: expected a boolean (true or false), not a number (got 1)"},
      {[&](json& d) { one_run(d)["failures"] = {"ok", 2}; },
       "results.json: runs[0].failures[1]: expected a string, not a number (got 2)"},
      // No flag per run is allocated: a huge count is a missing run.
      {[](json& d) { d["runs_total"] = 1e15; }, "merge: runs: run 0 is missing (a shard was not given)"},
  };
  for (const Case& c : cases) {
    const std::string message = error(c.edit);
    EXPECT_NE(message.find(c.expected), std::string::npos) << "expected: " << c.expected << "\n     got: " << message;
  }
  // Through the CLI: exit status 2 (a missing "runs" was exit 1).
  const std::string file = testing_support::ScratchPath("results_without_runs.json");
  testing_support::WriteTextFile(file, R"({"format": "lpv-campaign-results/1", "campaign": "m", "runs_total": 0})");
  auto r = testing_support::RunLpv("campaign merge " + file);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find(file + ": runs: missing required key"), std::string::npos) << r.err;
  testing_support::WriteTextFile(
      file, R"({"format": "lpv-campaign-results/1", "campaign": "m", "runs_total": 0, "runs": [], "runs": []})");
  r = testing_support::RunLpv("campaign merge " + file);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find(file + ": runs: duplicate key in a JSON object (got \"runs\")"), std::string::npos) << r.err;
}

TEST(CampaignTest, SignalsKeepTheirRatesAndSeeds) {
  const json noisy = {{"type", "noisy"}, {"center", 0.5}, {"amplitude", 0.4}, {"rate", 0.9}, {"segment", 1.0}};
  const TimeSignal a = TimeSignal::Parse(noisy, "t", "s", 3), b = TimeSignal::Parse(noisy, "t", "s", 3),
                   c = TimeSignal::Parse(noisy, "t", "s", 4);
  double differs = 0.0;
  for (int k = 0; k < 5000; ++k) {
    const double t = 0.01 * k;
    EXPECT_EQ(a.Evaluate(t), b.Evaluate(t));
    EXPECT_GE(a.Evaluate(t), 0.1 - 1e-12);
    EXPECT_LE(a.Evaluate(t), 0.9 + 1e-12);
    EXPECT_LE(std::abs(a.Evaluate(t + 0.01) - a.Evaluate(t)), 0.9 * 0.01 * (1 + 1e-9));
    differs = std::max(differs, std::abs(a.Evaluate(t) - c.Evaluate(t)));
  }
  EXPECT_GT(differs, 0.01);
  const TimeSignal rev = TimeSignal::Parse(
      {{"type", "reversal"}, {"from", 0}, {"to", 0.9}, {"start", 1}, {"rate", 0.9}, {"hold", 2}}, "t", "s");
  EXPECT_DOUBLE_EQ(rev.Evaluate(1.5), 0.45);
  EXPECT_DOUBLE_EQ(rev.Evaluate(3.0), 0.9);
  EXPECT_NEAR(rev.Evaluate(4.5), 0.45, 1e-12);
  EXPECT_EQ(rev.Events(), (std::vector<double>{1, 2, 4, 5}));
  EXPECT_DOUBLE_EQ(TimeSignal::Parse(json::parse(R"({"type": "sum", "terms": [1, {"type": "step", "at": 2, "to": 3}]})"),
                                     "t", "s").Evaluate(2.5), 4.0);
}

std::string Dump(const std::vector<CampaignResult>& results) {
  json all = json::array();
  for (const CampaignResult& r : results) all.push_back(ResultJson(r));
  return all.dump();
}

TEST(CampaignTest, ResultsDoNotDependOnThreadsOrShards) {
  const Campaign c = Parse(Small());
  const std::vector<CampaignResult> one = RunCampaign(c, {1, 0, 1, {}});
  ASSERT_EQ(one.size(), c.runs.size());
  EXPECT_EQ(Dump(RunCampaign(c, {2, 0, 1, {}})), Dump(one));
  EXPECT_EQ(Dump(RunCampaign(c, {3, 0, 1, {}})), Dump(one));
  std::vector<json> docs;
  std::vector<std::string> names;
  for (std::size_t s = 0; s < 3; ++s) {
    docs.push_back(ResultsDocument(c, RunCampaign(c, {2, s, 3, {}}), s, 3));
    names.push_back("shard " + std::to_string(s));
  }
  const MergedResults merged = MergeResults({docs[2], docs[0], docs[1]}, {names[2], names[0], names[1]});
  EXPECT_EQ(Dump(merged.results), Dump(one));
  EXPECT_THROW(MergeResults({docs[0], docs[1]}, {"a", "b"}), InputError);           // shard 2 missing
  EXPECT_THROW(MergeResults({docs[0], docs[0], docs[1], docs[2]}, {"a", "a", "b", "c"}), InputError);  // twice
  EXPECT_THROW(RunCampaign(c, {1, 3, 3, {}}), InputError);
  EXPECT_THROW(RunCampaign(c, {0, 0, 1, {}}), InputError);
}

TEST(CampaignTest, FaultsHaveTheirEffects) {
  const Campaign c = Parse(Small());
  const std::vector<CampaignResult> r = RunCampaign(c, {2, 0, 1, {}});
  const CampaignResult& nominal = r[0];
  const CampaignResult& dropout = r[6];
  const CampaignResult& limit = r[7];
  ASSERT_EQ(dropout.name, "dropout");
  EXPECT_EQ(nominal.metrics.fallback_activations, 0.0);
  // The conditioner holds its last valid value for the 2 s of the dropout.
  EXPECT_EQ(dropout.metrics.fallback_activations, 1.0);
  EXPECT_NEAR(dropout.metrics.holding_time, 2.0, 0.011);
  // |u| <= 0.5 is enforced, and reached.
  ASSERT_EQ(limit.name, "limit");
  EXPECT_LE(limit.metrics.peak_control, 0.5 + 1e-12);
  EXPECT_GT(limit.metrics.saturation_time, 0.0);
  EXPECT_GT(nominal.metrics.peak_control, 0.5);
  // Monte Carlo runs differ from each other (their draws and noise).
  EXPECT_NE(r[1].metrics.rms_error, r[2].metrics.rms_error);
  for (const CampaignResult& x : r) EXPECT_TRUE(x.completed) << x.name << ": " << x.status;
}

TEST(CampaignTest, CriteriaJudgeEveryMetric) {
  CampaignResult r;
  r.metrics.peak_error = 0.3;
  r.metrics.fallback_activations = 2;
  Judge({{"peak_error", 0.25}, {"fallback_activations", 2}}, &r);
  EXPECT_FALSE(r.passed);
  ASSERT_EQ(r.failures.size(), 1u);
  EXPECT_EQ(r.failures[0].rfind("peak_error 0.3 > 0.25", 0), 0u);
  r.completed = false;
  r.status = "integration too_much_work";
  Judge({}, &r);
  EXPECT_FALSE(r.passed);
  EXPECT_THROW(r.metrics.Value("nope"), std::invalid_argument);
}

// Issue 24 item 9: the summary's header columns ran together ("sat
// [s]recovery [s]"): every header is now two spaces or more from the next,
// and each value ends where its header ends (right-aligned columns), with
// widths that fit long values too.
TEST(CampaignTest, SummaryColumnsAreSeparatedAndAligned) {
  std::vector<CampaignResult> results(2);
  results[0].kind = "monte_carlo";
  results[0].metrics.recovery_time = 18.0;
  results[0].metrics.saturation_time = 123456.789;
  results[1].index = 1;
  results[1].kind = "fault";
  results[1].metrics.rms_error = 0.0835426;
  results[1].metrics.fallback_activations = 3;
  std::ostringstream out;
  PrintSummary(out, "c", results);
  std::istringstream in(out.str());
  std::string title, header, first, second;
  std::getline(in, title);
  std::getline(in, header);
  std::getline(in, first);
  std::getline(in, second);
  const std::vector<std::string> names = {"kind",      "runs",    "passed",       "e_rms max", "e_max max",
                                          "u_max max", "sat [s]", "recovery [s]", "hold [s]",  "fallbacks"};
  std::size_t from = 0;
  for (std::size_t c = 0; c < names.size(); ++c) {
    const std::size_t at = header.find(names[c], from);
    ASSERT_NE(at, std::string::npos) << header;
    if (c > 0) {
      EXPECT_GE(at, from + 2) << names[c] << " touches its neighbour: " << header;
    }
    from = at + names[c].size();
    if (c > 0) {
      // Right-aligned: the character where the header ends closes a value
      // on both rows (a digit), and the next one is a space or the end.
      for (const std::string& row : {first, second}) {
        ASSERT_GE(row.size(), from) << row;
        EXPECT_TRUE(std::isdigit(static_cast<unsigned char>(row[from - 1]))) << names[c] << ": " << row;
        EXPECT_TRUE(row.size() == from || row[from] == ' ') << names[c] << ": " << row;
      }
    }
  }
  EXPECT_NE(second.find("0.08354"), std::string::npos) << second;  // 4 significant digits
}

TEST(CampaignTest, CommandRunsShardsAndMerges) {
  const std::string file = testing_support::ScratchPath("small_campaign.json");
  std::ofstream(file) << Small().dump();
  const std::string a = testing_support::ScratchPath("shard_a.json"), b = testing_support::ScratchPath("shard_b.json");
  const std::string csv = testing_support::ScratchPath("campaign.csv");
  ASSERT_EQ(testing_support::RunLpv("campaign " + file + " --shard 0/2 --threads 2 --out " + a).status, 0);
  ASSERT_EQ(testing_support::RunLpv("campaign " + file + " --shard 1/2 --out " + b).status, 0);
  const auto m = testing_support::RunLpv("campaign merge " + a + " " + b + " --csv " + csv);
  ASSERT_EQ(m.status, 0) << m.err;
  EXPECT_NE(m.out.find("8 runs"), std::string::npos) << m.out;
  const std::string text = testing_support::ReadTextFile(csv);
  EXPECT_EQ(text.substr(0, text.find(',')), "index");
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 9);
  const auto full = testing_support::RunLpv("campaign " + file + " --json");
  ASSERT_EQ(full.status, 0) << full.err;
  EXPECT_EQ(json::parse(full.out)["runs"].size(), 8u);
  EXPECT_EQ(testing_support::RunLpv("campaign " + file + " --shard 2/2").status, 2);
  EXPECT_EQ(testing_support::RunLpv("campaign merge " + a).status, 2);  // shard 1 missing
  EXPECT_EQ(testing_support::RunLpv("campaign").status, 2);
}

}  // namespace
}  // namespace lpv
