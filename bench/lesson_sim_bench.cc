// The lesson's 40 s scenario (dt = 0.002 s, 20001 samples, no CSV) three ways:
//   lpv runtime + RK4, lpv runtime + CVODE (rtol 1e-8), and the plain
//   transcription of the lesson's program (lesson_reference), the peer.
// Reports ms per scenario, heap allocations per run, and after the run the
// ratios lpv_rk4 / reference and cvode / reference.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <map>
#include <string>

#include "bench/support/alloc_counter.h"
#include "lpv/sim/cvode_factory.h"
#include "lpv/sim/rk4_integrator.h"
#include "examples/lesson/lesson_reference.h"
#include "examples/lesson/lesson_scenario.h"

namespace {

// Mean seconds per scenario of the last (longest) run of each benchmark.
std::map<std::string, double>& SecondsPerRun() {
  static std::map<std::string, double> seconds;
  return seconds;
}

template <typename Body>
void Measure(benchmark::State& state, const std::string& name, Body body) {
  const std::uint64_t allocations_before = lpv::bench::AllocationCount();
  const auto start = std::chrono::steady_clock::now();
  for (auto _ : state) body();
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double runs = static_cast<double>(state.iterations());
  SecondsPerRun()[name] = seconds / runs;
  state.counters["allocs_per_run"] =
      static_cast<double>(lpv::bench::AllocationCount() - allocations_before) / runs;
  state.counters["samples_per_s"] = benchmark::Counter(20001.0 * runs, benchmark::Counter::kIsRate);
}

lpv::lesson::LessonScenarioOptions Options() {
  lpv::lesson::LessonScenarioOptions options;  // the lesson's defaults: nodes {0, .5, 1}, dt, T
  options.record = false;                      // metrics only, no trace / CSV
  return options;
}

void BM_LessonLpvRk4(benchmark::State& state) {
  lpv::lesson::LessonScenario scenario(Options());
  lpv::Rk4Integrator rk4;
  Measure(state, "lpv_rk4", [&] {
    const lpv::SimulationResult result = scenario.Run(rk4);
    benchmark::DoNotOptimize(result.metrics.rms_error);
  });
}

void BM_LessonLpvCvode(benchmark::State& state) {
  lpv::lesson::LessonScenario scenario(Options());
  lpv::CvodeOptions options;
  options.rtol = 1e-8;
  auto cvode = lpv::MakeCvodeIntegrator(options);
  Measure(state, "lpv_cvode", [&] {
    const lpv::SimulationResult result = scenario.Run(*cvode);
    benchmark::DoNotOptimize(result.metrics.rms_error);
  });
}

void BM_LessonReference(benchmark::State& state) {
  const std::vector<double> nodes = lpv::lesson::DefaultLessonNodes();
  Measure(state, "reference", [&] {
    const lpv::lesson::ReferenceMetrics metrics =
        lpv::lesson::RunLessonReference(nodes, 0.002, 40.0);
    benchmark::DoNotOptimize(metrics.rms_error);
  });
}

BENCHMARK(BM_LessonReference)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LessonLpvRk4)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LessonLpvCvode)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  const auto& seconds = SecondsPerRun();
  const auto reference = seconds.find("reference");
  if (reference != seconds.end() && reference->second > 0.0) {
    for (const char* name : {"lpv_rk4", "lpv_cvode"}) {
      const auto it = seconds.find(name);
      if (it == seconds.end()) continue;
      std::printf("ratio %s / reference: %.2f (%.3f ms vs %.3f ms per 40 s scenario)\n", name,
                  it->second / reference->second, 1e3 * it->second, 1e3 * reference->second);
    }
  }
  return 0;
}
