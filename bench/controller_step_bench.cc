// ScheduledController::Step cost for a 1-D schedule (20 non-uniform
// breakpoints) and a 3-D schedule (10 x 8 x 6 non-uniform), with gain shapes
// m x n = 4 x 2 and 2 x 4 and one reference. The scheduling point cycles
// through a precomputed pseudo-random sequence so that the cell search is
// exercised. Counter allocs_per_step: C-allocator calls (malloc and friends,
// hence also operator new) per Step inside the timed loop. It must be 0: a
// benchmark that allocates is reported with SkipWithError and the program
// exits with status 1, so that its CTest smoke test fails.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "bench/support/alloc_counter.h"
#include "lpv/schedule/scheduled_controller.h"

namespace lpv {
namespace {

// Set by a benchmark that saw an allocation inside its timed loop; main()
// then exits with status 1.
bool g_allocated_in_step = false;

// `count` strictly increasing, non-uniform breakpoints on [lo, hi]
// (quadratic spacing: dense near lo).
std::vector<double> NonUniformAxis(std::size_t count, double lo, double hi) {
  std::vector<double> points(count);
  for (std::size_t i = 0; i < count; ++i) {
    const double s = static_cast<double>(i) / static_cast<double>(count - 1);
    points[i] = lo + (hi - lo) * s * s;
  }
  return points;
}

std::shared_ptr<const GainTable> MakeTable(int dims, int m, int n) {
  std::vector<GridAxis> axes;
  if (dims == 1) {
    axes.push_back({"rho", "1", NonUniformAxis(20, 0.0, 1.0)});
  } else {
    axes.push_back({"mach", "1", NonUniformAxis(10, 0.2, 0.9)});
    axes.push_back({"alt", "km", NonUniformAxis(8, 0.0, 12.0)});
    axes.push_back({"mass", "t", NonUniformAxis(6, 40.0, 70.0)});
  }
  RectilinearGrid grid(std::move(axes));
  std::mt19937 engine(17);
  std::uniform_real_distribution<double> dist(-1.0, 1.0);
  auto random = [&] { return dist(engine); };
  std::vector<GainNode> nodes;
  nodes.reserve(grid.size());
  for (std::size_t k = 0; k < grid.size(); ++k) {
    nodes.push_back({Eigen::MatrixXd::NullaryExpr(m, n, random),
                     Eigen::MatrixXd::NullaryExpr(m, 1, random),
                     Eigen::VectorXd::NullaryExpr(n, random),
                     Eigen::VectorXd::NullaryExpr(m, random)});
  }
  return std::make_shared<const GainTable>(
      "bench", 1, std::move(grid), SignalList::Anonymous(static_cast<std::size_t>(n), "x"),
      SignalList::Anonymous(static_cast<std::size_t>(m), "u"), SignalList::Anonymous(1, "r"),
      std::move(nodes));
}

// Args: {dims, m, n}.
void BM_ControllerStep(benchmark::State& state) {
  const int dims = static_cast<int>(state.range(0));
  const int m = static_cast<int>(state.range(1));
  const int n = static_cast<int>(state.range(2));
  const auto table = MakeTable(dims, m, n);
  ActuatorLimits limits{Eigen::VectorXd::Constant(m, -2.0), Eigen::VectorXd::Constant(m, 2.0)};
  ScheduledController controller(table, limits);

  // 1024 scheduling points (a power of two: cheap wrap), slightly beyond the
  // box on every axis so that clamping is exercised too.
  constexpr std::size_t kPoints = 1024;
  const RectilinearGrid& grid = table->grid();
  std::vector<double> rho(kPoints * grid.dims());
  std::mt19937 engine(23);
  for (std::size_t a = 0; a < grid.dims(); ++a) {
    const double lo = grid.axis(a).points.front(), hi = grid.axis(a).points.back();
    const double margin = 0.02 * (hi - lo);
    std::uniform_real_distribution<double> dist(lo - margin, hi + margin);
    for (std::size_t k = 0; k < kPoints; ++k) rho[k * grid.dims() + a] = dist(engine);
  }
  std::vector<double> x(static_cast<std::size_t>(n), 0.05);
  const double r = 0.3;
  std::vector<double> u(static_cast<std::size_t>(m));

  std::size_t k = 0;
  std::uint32_t flags = 0;
  const std::uint64_t allocs_before = bench::AllocationCount();
  for (auto _ : state) {
    flags |= controller.Step(&rho[k * grid.dims()], x.data(), &r, u.data());
    benchmark::DoNotOptimize(u.data());
    benchmark::ClobberMemory();
    k = (k + 1) & (kPoints - 1);
  }
  const std::uint64_t allocs_after = bench::AllocationCount();
  benchmark::DoNotOptimize(flags);
  const std::uint64_t allocations = allocs_after - allocs_before;
  state.counters["allocs_per_step"] =
      static_cast<double>(allocations) / static_cast<double>(state.iterations());
  std::string label = std::to_string(dims) + "-D " + std::to_string(grid.size()) + " nodes, K " +
                      std::to_string(m) + "x" + std::to_string(n);
  if (!bench::AllocationCountingEnabled()) label += " (allocation counting off: sanitizer build)";
  state.SetLabel(label);
  if (allocations > 0) {
    g_allocated_in_step = true;
    const std::string message = "ScheduledController::Step allocated: " +
                                std::to_string(allocations) + " allocation calls in " +
                                std::to_string(state.iterations()) + " steps (must be 0)";
    state.SkipWithError(message.c_str());
  }
}

BENCHMARK(BM_ControllerStep)
    ->ArgNames({"dims", "m", "n"})
    ->Args({1, 4, 2})
    ->Args({1, 2, 4})
    ->Args({3, 4, 2})
    ->Args({3, 2, 4});

}  // namespace

/// Whether any benchmark of this program allocated inside its timed loop.
bool AllocatedInStep() { return g_allocated_in_step; }

}  // namespace lpv

// BENCHMARK_MAIN, plus a failing exit status when a step allocated (Google
// Benchmark itself exits 0 after SkipWithError).
int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  if (lpv::AllocatedInStep()) {
    std::fprintf(stderr, "FAILED: ScheduledController::Step allocated (see the errors above)\n");
    return 1;
  }
  return 0;
}
