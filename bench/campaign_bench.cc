// Monte Carlo runs per second of the lesson's scenario (issue 5 item 6): the
// campaign runner's lesson loop (40 s, dt 0.002, the lesson's schedule and
// reference, 8 Monte Carlo draws of coefficients, sensor noise, delay and
// actuator lag) with the lesson's RK4 and with CVODE at four tolerances, in
// the same binary, one thread. After the runs it prints, per integrator,
// runs per second, the ratio to RK4, and the accuracy reached: the largest
// difference in e_RMS and e_max over the draws from CVODE at rtol 1e-12
// (atol 1e-14), the reference.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "lpv/campaign/campaign.h"
#include "lpv/sim/cvode_factory.h"
#include "lpv/sim/rk4_integrator.h"
#include "examples/lesson/lesson_campaign.h"
#include "examples/lesson/lesson_design.h"
#include "examples/lesson/lesson_registration.h"

namespace {

const lpv::Campaign& MonteCarlo() {
  lpv::lesson::RegisterLesson();  // the scenario "lesson" (campaign_plant.h)
  static const lpv::Campaign campaign = lpv::ParseCampaign(R"({
    "format": "lpv-campaign/1", "name": "bench", "dt": 0.002, "duration": 40, "seed": 5,
    "monte_carlo": {"runs": 8, "uncertainty": {"a": [0.8, 1.2], "b": [0.8, 1.2], "g": [0.85, 1.15]},
                    "sensor_noise": 0.002, "delay_samples": [0, 5], "actuator_tau": [0, 0.05]}})",
                                                           "campaign bench");
  return campaign;
}

std::shared_ptr<const lpv::GainTable> Table() {
  static const auto table = std::make_shared<const lpv::GainTable>(lpv::lesson::MakeLessonGainTable(MonteCarlo().nodes));
  return table;
}

struct Outcome {
  double seconds_per_run = 0.0;
  std::vector<double> rms, peak;
};

std::map<std::string, Outcome>& Outcomes() {
  static std::map<std::string, Outcome> outcomes;
  return outcomes;
}

std::unique_ptr<lpv::Integrator> Make(double rtol) {
  if (rtol <= 0.0) return std::make_unique<lpv::Rk4Integrator>();
  lpv::CvodeOptions o;
  o.rtol = rtol;
  o.atol = rtol * 1e-2;
  return lpv::MakeCvodeIntegrator(o);
}

void Run(benchmark::State& state, const std::string& name, double rtol) {
  const lpv::Campaign& c = MonteCarlo();
  auto integrator = Make(rtol);
  Outcome outcome;
  std::size_t runs = 0;
  const auto start = std::chrono::steady_clock::now();
  for (auto _ : state) {
    const lpv::CampaignRun& run = c.runs[runs % c.runs.size()];
    const lpv::CampaignResult r = lpv::lesson::RunLessonCampaign(c, run, Table(), *integrator);
    if (outcome.rms.size() < c.runs.size()) {
      outcome.rms.push_back(r.metrics.rms_error);
      outcome.peak.push_back(r.metrics.peak_error);
    }
    ++runs;
  }
  outcome.seconds_per_run = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() /
                            static_cast<double>(runs);
  // Draws not reached by the timing loop are run once for the accuracy.
  for (std::size_t k = outcome.rms.size(); k < c.runs.size(); ++k) {
    const lpv::CampaignResult r = lpv::lesson::RunLessonCampaign(c, c.runs[k], Table(), *integrator);
    outcome.rms.push_back(r.metrics.rms_error);
    outcome.peak.push_back(r.metrics.peak_error);
  }
  state.counters["runs_per_s"] = benchmark::Counter(static_cast<double>(runs), benchmark::Counter::kIsRate);
  Outcomes()[name] = outcome;
}

void BM_Rk4(benchmark::State& s) { Run(s, "rk4 dt 0.002", 0.0); }
void BM_Cvode4(benchmark::State& s) { Run(s, "cvode rtol 1e-4", 1e-4); }
void BM_Cvode6(benchmark::State& s) { Run(s, "cvode rtol 1e-6", 1e-6); }
void BM_Cvode8(benchmark::State& s) { Run(s, "cvode rtol 1e-8", 1e-8); }
void BM_Cvode10(benchmark::State& s) { Run(s, "cvode rtol 1e-10", 1e-10); }

BENCHMARK(BM_Rk4)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Cvode4)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Cvode6)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Cvode8)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Cvode10)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  // The reference: CVODE at rtol 1e-12 on every draw.
  const lpv::Campaign& c = MonteCarlo();
  lpv::CvodeOptions tight;
  tight.rtol = 1e-12;
  tight.atol = 1e-14;
  auto reference = lpv::MakeCvodeIntegrator(tight);
  std::vector<double> rms, peak;
  for (const lpv::CampaignRun& run : c.runs) {
    const lpv::CampaignResult r = lpv::lesson::RunLessonCampaign(c, run, Table(), *reference);
    rms.push_back(r.metrics.rms_error);
    peak.push_back(r.metrics.peak_error);
  }
  const auto rk4 = Outcomes().find("rk4 dt 0.002");
  std::printf("%-18s %12s %14s %16s %16s\n", "integrator", "runs/s", "speed vs rk4", "max |d e_RMS|", "max |d e_max|");
  for (const auto& [name, o] : Outcomes()) {
    double drms = 0.0, dpeak = 0.0;
    for (std::size_t k = 0; k < rms.size() && k < o.rms.size(); ++k) {
      drms = std::max(drms, std::abs(o.rms[k] - rms[k]));
      dpeak = std::max(dpeak, std::abs(o.peak[k] - peak[k]));
    }
    const double ratio = rk4 != Outcomes().end() ? rk4->second.seconds_per_run / o.seconds_per_run : 0.0;
    std::printf("%-18s %12.2f %14.3f %16.3g %16.3g\n", name.c_str(), 1.0 / o.seconds_per_run, ratio, drms, dpeak);
  }
  return 0;
}
