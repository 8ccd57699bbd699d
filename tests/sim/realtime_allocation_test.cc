// The real-time paths allocate nothing (docs/design.md; lpv rule): after a
// warm-up, many calls of each real-time function make 0 calls to the C
// allocator (malloc, calloc, realloc, aligned variants; operator new goes
// through malloc), counted process-wide by tests/support/malloc_counter.
//
// Covered: ScheduledController::Step (1-D and 3-D tables; rho in range, out
// of range and NaN; NaN state and reference), ScheduleConditioner::Update
// (normal and every fault) and Reset, MultilinearInterpolator::Locate +
// Weights, Rk4Integrator::Advance and the CVODE integrator's Advance.
//
// In the sanitizer build (LPV_SANITIZE) ASan owns malloc, nothing is counted
// and every test here is skipped.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <memory>
#include <new>
#include <ostream>
#include <random>
#include <string>
#include <vector>

#include "lpv/model/interpolation.h"
#include "lpv/schedule/schedule_conditioner.h"
#include "lpv/schedule/scheduled_controller.h"
#include "lpv/sim/cvode_factory.h"
#include "lpv/sim/rk4_integrator.h"
#include "tests/support/malloc_counter.h"

namespace lpv {
namespace {

using testing_support::MallocCount;
using testing_support::MallocCountingEnabled;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// Calls per measured region (after the warm-up).
constexpr int kCalls = 2000;
constexpr int kWarmUp = 20;

#define LPV_SKIP_UNLESS_COUNTING()                                         \
  do {                                                                     \
    if (!MallocCountingEnabled()) {                                        \
      GTEST_SKIP() << "malloc counting is compiled out (sanitizer build)"; \
    }                                                                      \
  } while (false)

// Runs body(i) for i < kWarmUp unmeasured, then for i < kCalls, and returns
// the number of allocation calls made during the second loop. `body` is a
// template parameter (no std::function, which could allocate).
template <typename Body>
std::uint64_t AllocationsOver(Body&& body) {
  for (int i = 0; i < kWarmUp; ++i) body(i);
  const std::uint64_t before = MallocCount();
  for (int i = 0; i < kCalls; ++i) body(i);
  return MallocCount() - before;
}

std::string PerCall(std::uint64_t allocations) {
  return std::to_string(allocations) + " allocation calls in " + std::to_string(kCalls) +
         " calls (" + std::to_string(static_cast<double>(allocations) / kCalls) + " per call)";
}

// A test-name suffix from a case label: letters and digits only ("1-D NaN
// rho" -> "1DNaNrho"), so that CTest names are stable and readable.
std::string NameFromLabel(const char* label) {
  std::string name;
  for (const char* c = label; *c != '\0'; ++c) {
    if (std::isalnum(static_cast<unsigned char>(*c)) != 0) name += *c;
  }
  return name;
}

// ---------------------------------------------------------------------------
// The counter counts.
// ---------------------------------------------------------------------------

// Stores into a volatile so that the compiler cannot elide a malloc/free pair.
void* volatile g_sink = nullptr;

TEST(RealtimeAllocationTest, CounterSeesAllocationsInTheMeasuredRegion) {
  LPV_SKIP_UNLESS_COUNTING();
  // Exactly one count per allocation call, of each kind.
  std::uint64_t before = MallocCount();
  for (int i = 0; i < 10; ++i) {
    g_sink = std::malloc(32);
    std::free(g_sink);
  }
  EXPECT_EQ(MallocCount() - before, 10u) << "malloc";

  before = MallocCount();
  g_sink = std::calloc(4, 8);
  g_sink = std::realloc(g_sink, 4096);
  std::free(g_sink);
  EXPECT_EQ(MallocCount() - before, 2u) << "calloc + realloc";

  before = MallocCount();
  void* aligned = nullptr;
  ASSERT_EQ(posix_memalign(&aligned, 64, 256), 0);
  g_sink = aligned;
  std::free(g_sink);
  g_sink = std::aligned_alloc(64, 256);
  std::free(g_sink);
  EXPECT_EQ(MallocCount() - before, 2u) << "posix_memalign + aligned_alloc";

  // operator new (libstdc++ calls malloc) and Eigen's heap matrices.
  before = MallocCount();
  int* boxed = new int(7);
  g_sink = boxed;
  delete boxed;
  EXPECT_GE(MallocCount() - before, 1u) << "operator new";

  before = MallocCount();
  {
    Eigen::MatrixXd m = Eigen::MatrixXd::Random(7, 9);
    g_sink = m.data();
  }
  EXPECT_GE(MallocCount() - before, 1u) << "Eigen::MatrixXd";

  // Through the measuring helper, as the real-time tests use it.
  const std::uint64_t seen = AllocationsOver([](int) {
    std::vector<double> v(3, 1.0);
    g_sink = v.data();
  });
  EXPECT_EQ(seen, static_cast<std::uint64_t>(kCalls)) << PerCall(seen);
}

// ---------------------------------------------------------------------------
// ScheduledController::Step
// ---------------------------------------------------------------------------

std::vector<double> Axis(std::size_t count, double lo, double hi) {
  std::vector<double> points(count);
  for (std::size_t i = 0; i < count; ++i) {
    const double s = static_cast<double>(i) / static_cast<double>(count - 1);
    points[i] = lo + (hi - lo) * s * s;  // non-uniform
  }
  return points;
}

// A table with m = 2 inputs, n = 3 states, p = 1 reference on a 1-D (12
// points) or 3-D (5 x 4 x 3) grid.
std::shared_ptr<const GainTable> MakeTable(int dims) {
  std::vector<GridAxis> axes;
  if (dims == 1) {
    axes.push_back({"rho", "1", Axis(12, 0.0, 1.0)});
  } else {
    axes.push_back({"mach", "1", Axis(5, 0.2, 0.9)});
    axes.push_back({"alt", "km", Axis(4, 0.0, 12.0)});
    axes.push_back({"mass", "t", Axis(3, 40.0, 70.0)});
  }
  RectilinearGrid grid(std::move(axes));
  std::mt19937 engine(5);
  std::uniform_real_distribution<double> dist(-1.0, 1.0);
  auto random = [&] { return dist(engine); };
  std::vector<GainNode> nodes;
  for (std::size_t k = 0; k < grid.size(); ++k) {
    nodes.push_back(
        {Eigen::MatrixXd::NullaryExpr(2, 3, random), Eigen::MatrixXd::NullaryExpr(2, 1, random),
         Eigen::VectorXd::NullaryExpr(3, random), Eigen::VectorXd::NullaryExpr(2, random)});
  }
  return std::make_shared<const GainTable>("rt", 1, std::move(grid), SignalList::Anonymous(3, "x"),
                                           SignalList::Anonymous(2, "u"),
                                           SignalList::Anonymous(1, "r"), std::move(nodes));
}

enum class RhoCase { kInRange, kOutOfRange, kNotANumber };

// kPoints scheduling points (dims each) of the requested kind.
constexpr std::size_t kPoints = 64;
std::vector<double> SchedulePoints(const RectilinearGrid& grid, RhoCase which) {
  std::vector<double> rho(kPoints * grid.dims());
  std::mt19937 engine(11);
  for (std::size_t a = 0; a < grid.dims(); ++a) {
    const double lo = grid.axis(a).points.front(), hi = grid.axis(a).points.back();
    std::uniform_real_distribution<double> inside(lo, hi);
    for (std::size_t k = 0; k < kPoints; ++k) {
      double value = inside(engine);
      if (which == RhoCase::kOutOfRange) value = (k % 2 == 0) ? lo - 1.0 - value : hi + 1.0 + value;
      if (which == RhoCase::kNotANumber && (k + a) % 2 == 0) value = kNaN;
      rho[k * grid.dims() + a] = value;
    }
  }
  return rho;
}

struct ControllerCase {
  int dims;
  RhoCase rho;
  bool nan_state;
  bool nan_reference;
  const char* label;
};

// gtest prints a parameter with PrintTo (otherwise as raw bytes).
void PrintTo(const ControllerCase& c, std::ostream* os) { *os << c.label; }

class ControllerStepAllocationTest : public ::testing::TestWithParam<ControllerCase> {};

TEST_P(ControllerStepAllocationTest, StepAllocatesNothing) {
  LPV_SKIP_UNLESS_COUNTING();
  const ControllerCase& c = GetParam();
  const auto table = MakeTable(c.dims);
  ActuatorLimits limits{Eigen::VectorXd::Constant(2, -0.5), Eigen::VectorXd::Constant(2, 0.5)};
  ScheduledController controller(table, limits);
  const std::vector<double> rho = SchedulePoints(table->grid(), c.rho);
  const std::size_t dims = table->grid().dims();
  std::array<double, 3> x{0.1, -0.2, 0.3};
  if (c.nan_state) x[1] = kNaN;
  const double r = c.nan_reference ? kInf : 0.4;
  std::array<double, 2> u{};
  std::uint32_t flags = 0;

  const std::uint64_t allocations = AllocationsOver([&](int i) {
    const std::size_t k = static_cast<std::size_t>(i) % kPoints;
    flags |= controller.Step(&rho[k * dims], x.data(), &r, u.data());
  });
  EXPECT_EQ(allocations, 0u) << c.label << ": " << PerCall(allocations);

  // The case exercised the intended branch.
  if (c.rho != RhoCase::kInRange) {
    EXPECT_NE(flags & kScheduleClamped, 0u) << c.label;
  }
  if (c.nan_state || c.nan_reference) {
    EXPECT_NE(flags & kNonFiniteInput, 0u) << c.label;
  }
  if (c.rho == RhoCase::kInRange && !c.nan_state && !c.nan_reference) {
    EXPECT_EQ(flags & (kScheduleClamped | kNonFiniteInput), 0u) << c.label;
  }
  EXPECT_TRUE(std::isfinite(u[0]) && std::isfinite(u[1])) << c.label;
}

INSTANTIATE_TEST_SUITE_P(
    Cases, ControllerStepAllocationTest,
    ::testing::Values(ControllerCase{1, RhoCase::kInRange, false, false, "1-D in range"},
                      ControllerCase{1, RhoCase::kOutOfRange, false, false, "1-D out of range"},
                      ControllerCase{1, RhoCase::kNotANumber, false, false, "1-D NaN rho"},
                      ControllerCase{1, RhoCase::kInRange, true, false, "1-D NaN state"},
                      ControllerCase{1, RhoCase::kInRange, false, true, "1-D inf reference"},
                      ControllerCase{3, RhoCase::kInRange, false, false, "3-D in range"},
                      ControllerCase{3, RhoCase::kOutOfRange, false, false, "3-D out of range"},
                      ControllerCase{3, RhoCase::kNotANumber, false, false, "3-D NaN rho"},
                      ControllerCase{3, RhoCase::kInRange, true, false, "3-D NaN state"},
                      ControllerCase{3, RhoCase::kNotANumber, true, true, "3-D all NaN"}),
    [](const ::testing::TestParamInfo<ControllerCase>& param_info) {
      return NameFromLabel(param_info.param.label);
    });

// ---------------------------------------------------------------------------
// ScheduleConditioner::Update and Reset
// ---------------------------------------------------------------------------

ConditionerOptions TwoChannelOptions() {
  ConditionerOptions options;
  options.dt = 0.002;
  ConditionerChannel a;
  a.name = "rho";
  a.min = 0.0;
  a.max = 1.0;
  a.tau = 0.1;
  a.rate_limit = 0.9;  // a step of 0.2 requests 2 /s
  a.max_jump = 0.5;
  a.stale_after = 0.01;
  ConditionerChannel b = a;
  b.name = "speed";
  b.min = 10.0;
  b.max = 50.0;
  b.rate_limit = 1000.0;
  b.max_jump = kInf;
  b.stale_after = kInf;
  options.channels = {a, b};
  return options;
}

// What channel 0's raw sample looks like in each measured call.
enum class RawCase {
  kNormal,
  kNotANumber,
  kInfinite,
  kStale,
  kNotANumberTime,
  kJump,
  kRateLimited,
  kClamped
};

struct ConditionerCase {
  RawCase raw;
  std::uint32_t expected_flag;  ///< must show up on channel 0
  const char* label;
};

void PrintTo(const ConditionerCase& c, std::ostream* os) { *os << c.label; }

class ConditionerAllocationTest : public ::testing::TestWithParam<ConditionerCase> {};

TEST_P(ConditionerAllocationTest, UpdateAllocatesNothing) {
  LPV_SKIP_UNLESS_COUNTING();
  const ConditionerCase& c = GetParam();
  ScheduleConditioner conditioner(TwoChannelOptions());
  const double dt = conditioner.options().dt;
  const std::array<double, 2> rho0{0.5, 30.0};
  conditioner.Reset(rho0.data(), 0.0);
  std::array<double, 2> filtered{};
  std::array<double, 2> normalized{};
  std::uint32_t flags = 0;
  int k = 0;  // sample counter across warm-up and measurement

  const std::uint64_t allocations = AllocationsOver([&](int) {
    ++k;
    const double t = k * dt;
    // Channel 0 oscillates gently around 0.5 unless the case says otherwise.
    double value = 0.5 + 0.01 * std::sin(0.01 * k);
    double timestamp = t;
    switch (c.raw) {
      case RawCase::kNormal:
        break;
      case RawCase::kNotANumber:
        value = kNaN;
        break;
      case RawCase::kInfinite:
        value = (k % 2 == 0) ? kInf : -kInf;
        break;
      case RawCase::kStale:
        timestamp = t - 1.0;
        break;
      case RawCase::kNotANumberTime:
        timestamp = kNaN;
        break;
      case RawCase::kJump:
        value = 0.5 + ((k % 2 == 0) ? 0.9 : -0.9);  // |jump| > max_jump = 0.5
        break;
      case RawCase::kRateLimited:
        value = (k % 400 < 200) ? 0.7 : 0.3;  // steps of 0.4 < max_jump
        break;
      case RawCase::kClamped:
        // Ramps above the envelope in valid steps of 0.01; the filter
        // follows and is held at max.
        value = std::min(0.5 + 0.01 * k, 1.4);
        break;
    }
    const std::array<ScheduleMeasurement, 2> raw{ScheduleMeasurement{value, timestamp},
                                                 ScheduleMeasurement{20.0 + 0.1 * (k % 7), t}};
    flags |= conditioner.Update(t, raw.data(), filtered.data(),
                                (k % 2 == 0) ? normalized.data() : nullptr);
  });
  EXPECT_EQ(allocations, 0u) << c.label << ": " << PerCall(allocations);
  if (c.expected_flag != kConditionerOk) {
    EXPECT_NE(flags & c.expected_flag, 0u) << c.label << ": the fault was not exercised";
  } else {
    EXPECT_EQ(flags, kConditionerOk) << c.label;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Cases, ConditionerAllocationTest,
    ::testing::Values(ConditionerCase{RawCase::kNormal, kConditionerOk, "normal"},
                      ConditionerCase{RawCase::kNotANumber, kRawNaN | kHoldingLastValid, "NaN"},
                      ConditionerCase{RawCase::kInfinite, kRawInfinite, "infinite"},
                      ConditionerCase{RawCase::kStale, kRawStale, "stale"},
                      ConditionerCase{RawCase::kNotANumberTime, kRawStale, "NaN timestamp"},
                      ConditionerCase{RawCase::kJump, kRawJump, "jump"},
                      ConditionerCase{RawCase::kRateLimited, kRateLimited, "rate limited"},
                      ConditionerCase{RawCase::kClamped, kEnvelopeClamped, "envelope clamped"}),
    [](const ::testing::TestParamInfo<ConditionerCase>& param_info) {
      return NameFromLabel(param_info.param.label);
    });

TEST(RealtimeAllocationTest, ConditionerResetAllocatesNothing) {
  LPV_SKIP_UNLESS_COUNTING();
  ScheduleConditioner conditioner(TwoChannelOptions());
  const std::array<std::array<double, 2>, 4> starts{
      {{0.5, 30.0}, {-3.0, 80.0}, {kNaN, kInf}, {-kInf, 12.0}}};
  std::uint32_t flags = 0;
  const std::uint64_t allocations = AllocationsOver([&](int i) {
    flags |= conditioner.Reset(starts[static_cast<std::size_t>(i) % starts.size()].data(), 0.0);
  });
  EXPECT_EQ(allocations, 0u) << PerCall(allocations);
  EXPECT_NE(flags & kEnvelopeClamped, 0u);
  EXPECT_NE(flags & kRawNaN, 0u);
}

// ---------------------------------------------------------------------------
// MultilinearInterpolator::Locate + Weights
// ---------------------------------------------------------------------------

TEST(RealtimeAllocationTest, LocateAndWeightsAllocateNothing) {
  LPV_SKIP_UNLESS_COUNTING();
  for (const int dims : {1, 3}) {
    const auto table = MakeTable(dims);
    const MultilinearInterpolator interpolator(table->grid());
    for (const RhoCase which : {RhoCase::kInRange, RhoCase::kOutOfRange, RhoCase::kNotANumber}) {
      const std::vector<double> rho = SchedulePoints(table->grid(), which);
      CellLocation location;
      CornerWeights corners;
      double weight_sum = 0.0;
      bool clamped = false;
      const std::uint64_t allocations = AllocationsOver([&](int i) {
        const std::size_t k = static_cast<std::size_t>(i) % kPoints;
        clamped = interpolator.Locate(&rho[k * table->grid().dims()], &location) || clamped;
        interpolator.Weights(location, &corners);
        weight_sum += corners.weight[0];
      });
      const std::string label =
          std::to_string(dims) + "-D, case " + std::to_string(static_cast<int>(which));
      EXPECT_EQ(allocations, 0u) << label << ": " << PerCall(allocations);
      EXPECT_EQ(clamped, which != RhoCase::kInRange) << label;
      EXPECT_TRUE(std::isfinite(weight_sum)) << label;
    }
  }
}

// ---------------------------------------------------------------------------
// Integrators
// ---------------------------------------------------------------------------

// A damped pendulum with a torque input and a length parameter:
//   theta' = omega,  omega' = -(g / l) sin(theta) - c omega + u.
class PendulumPlant final : public ContinuousPlant {
 public:
  PendulumPlant()
      : states_(std::vector<Signal>{{"theta", "rad"}, {"omega", "rad/s"}}),
        inputs_(std::vector<Signal>{{"torque", "1/s^2"}}),
        parameters_(std::vector<Signal>{{"length", "m"}}) {}
  const SignalList& states() const override { return states_; }
  const SignalList& inputs() const override { return inputs_; }
  const SignalList& parameters() const override { return parameters_; }
  void Derivative(double, const double* x, const double* u, const double* p,
                  double* xdot) const noexcept override {
    xdot[0] = x[1];
    xdot[1] = -(9.81 / p[0]) * std::sin(x[0]) - 0.4 * x[1] + u[0];
  }

 private:
  SignalList states_, inputs_, parameters_;
};

// Advances `integrator` over control intervals of 0.01 s with a varying
// input; returns the allocations of the measured intervals and the number of
// Advance calls that did not succeed.
std::uint64_t AdvanceAllocations(const ContinuousPlant& plant, Integrator& integrator,
                                 int* failures) {
  integrator.Initialize(plant);
  std::array<double, 2> x{0.3, 0.0};
  const double length = 0.8;
  const double h = 0.01;
  int failed = 0;
  int k = 0;
  const std::uint64_t allocations = AllocationsOver([&](int) {
    const double t0 = k * h;
    const double u = 0.5 * std::sin(0.05 * k);
    if (integrator.Advance(t0, h, &u, &length, x.data()) != IntegrationStatus::kSuccess) ++failed;
    ++k;
  });
  *failures = failed;
  return allocations;
}

TEST(RealtimeAllocationTest, Rk4AdvanceAllocatesNothing) {
  LPV_SKIP_UNLESS_COUNTING();
  for (const int substeps : {1, 4}) {
    Rk4Options options;
    options.substeps = substeps;
    Rk4Integrator rk4(options);
    const PendulumPlant plant;
    int failures = 0;
    const std::uint64_t allocations = AdvanceAllocations(plant, rk4, &failures);
    EXPECT_EQ(allocations, 0u) << "rk4, " << substeps << " substeps: " << PerCall(allocations);
    EXPECT_EQ(failures, 0);
  }
}

TEST(RealtimeAllocationTest, CvodeAdvanceAllocatesNothing) {
  LPV_SKIP_UNLESS_COUNTING();
  const PendulumPlant plant;
  const std::unique_ptr<Integrator> cvode = MakeCvodeIntegrator();
  int failures = 0;
  const std::uint64_t allocations = AdvanceAllocations(plant, *cvode, &failures);
  EXPECT_EQ(allocations, 0u) << "cvode: " << PerCall(allocations);
  EXPECT_EQ(failures, 0);
}

TEST(RealtimeAllocationTest, AdvanceWithAnInvalidIntervalAllocatesNothing) {
  LPV_SKIP_UNLESS_COUNTING();
  const PendulumPlant plant;
  Rk4Integrator rk4;
  const std::unique_ptr<Integrator> cvode = MakeCvodeIntegrator();
  for (Integrator* integrator : {static_cast<Integrator*>(&rk4), cvode.get()}) {
    integrator->Initialize(plant);
    std::array<double, 2> x{0.3, 0.0};
    const double u = 0.0, length = 0.8;
    int rejected = 0;
    const std::uint64_t allocations = AllocationsOver([&](int i) {
      const double h = (i % 2 == 0) ? -0.01 : kNaN;
      if (integrator->Advance(0.0, h, &u, &length, x.data()) ==
          IntegrationStatus::kInvalidInterval) {
        ++rejected;
      }
    });
    EXPECT_EQ(allocations, 0u) << integrator->name() << ": " << PerCall(allocations);
    EXPECT_EQ(rejected, kCalls + kWarmUp) << integrator->name();
  }
}

}  // namespace
}  // namespace lpv
