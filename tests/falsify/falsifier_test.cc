// Tests of lpv/falsify/falsifier.h:
//  - the catalog's time-varying instabilities (every frozen system stable)
//    are found, at least as fast as the published trajectories grow
//    (Markus-Yamabe 1/2, Vinograd 2: those trajectories are admissible in
//    the catalog's octagons, so the best admissible growth is at least
//    that), confirmed by CVODE and by the simulation;
//  - no loop is falsified at or below a rate it is certified for (the
//    certificate proves decay along every admissible schedule), over several
//    seeds;
//  - schedules are admissible (inside the set, within the rate bounds);
//  - frozen instability is found with its spectral abscissa;
//  - the same seed gives the same answer; bad options are rejected.
#include "lpv/falsify/falsifier.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "lpv/analysis/closed_loop.h"
#include "lpv/core/error.h"
#include "lpv/model/problem_file.h"
#include "examples/lesson/lesson_design.h"
#include "examples/lesson/lesson_lpv.h"
#include "tests/support/cli_runner.h"

namespace lpv {
namespace {

LpvProblem Catalog(const std::string& name) {
  return LoadProblemFile(std::string(LPV_SOURCE_DIR) + "/problems/catalog/" + name);
}

TEST(FalsifierTest, ClassicalTimeVaryingInstabilitiesAreFound) {
  for (const auto& [file, published] : {std::pair<std::string, double>{"markus_yamabe.json", 0.5},
                                        std::pair<std::string, double>{"vinograd.json", 2.0}}) {
    const FalsifyReport r = FalsifyModel(Catalog(file).model, {});
    ASSERT_TRUE(r.found) << file << ": " << r.summary;
    EXPECT_GE(r.growth_rate, published) << file;
    // The optimiser's midpoint rule, the CVODE monodromy and the simulated
    // growth over whole periods agree (dwell-only schedules: the midpoint
    // rule is exact there, so to CVODE's tolerance).
    EXPECT_NEAR(r.growth_rate_magnus, r.growth_rate, 1e-6 * r.growth_rate) << file;
    EXPECT_NEAR(r.simulated_growth_rate, r.growth_rate, 1e-3 * r.growth_rate) << file;
    // Every waypoint is a point of the polytope.
    for (const Eigen::VectorXd& w : r.schedule.waypoints) {
      EXPECT_NEAR(w.sum(), 1.0, 1e-12);
      EXPECT_GE(w.minCoeff(), 0.0);
    }
  }
}

// Checks that consecutive trajectory rows move within the rate bounds.
void ExpectAdmissible(const FalsifyReport& r) {
  const Eigen::MatrixXd& c = r.trajectory;
  for (Eigen::Index k = 0; k + 1 < c.rows(); ++k) {
    const double dt = c(k + 1, 0) - c(k, 0);
    for (Eigen::Index j = 0; j + 1 < c.cols(); ++j) {
      const double delta = c(k + 1, j + 1) - c(k, j + 1);
      EXPECT_GE(c(k, j + 1), r.space.lo(j) - 1e-12);
      EXPECT_LE(c(k, j + 1), r.space.hi(j) + 1e-12);
      if (delta == 0.0) continue;
      if (dt == 0.0) {  // a switch: the rate must be unbounded that way
        EXPECT_TRUE(std::isinf(delta > 0 ? r.space.rate_hi(j) : r.space.rate_lo(j)));
      } else {
        // |delta| <= bound dt, up to rounding of the corner times and values.
        EXPECT_LE(delta, r.space.rate_hi(j) * dt * (1 + 1e-9) + 1e-12);
        EXPECT_GE(delta, r.space.rate_lo(j) * dt * (1 + 1e-9) - 1e-12);
      }
    }
  }
}

TEST(FalsifierTest, CertifiedLoopsAreNotFalsifiedAtTheirCertifiedRates) {
  // problems/inverse_mass_oscillator.json: basis:1/q,q certifies |q'| <=
  // 28.75 (basis_certification_test, docs/catalog.md); spring.json is certified at
  // its rate 0.5 with an affine P. The lesson's table is certified at any
  // rate with a constant P (lesson_certification_test).
  const LpvProblem oscillator = LoadProblemFile(testing_support::ProblemPath("inverse_mass_oscillator.json"));
  const LpvProblem spring = LoadProblemFile(testing_support::ProblemPath("spring.json"));
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    FalsifyOptions o;
    o.seed = seed;
    o.rate = 28.0;
    const FalsifyReport a = FalsifyModel(oscillator.model, o);
    EXPECT_FALSE(a.found) << a.summary;
    EXPECT_LT(a.growth_rate, 0.0);
    ExpectAdmissible(a);
    FalsifyOptions s;
    s.seed = seed;
    const FalsifyReport b = FalsifyModel(spring.model, s);
    EXPECT_FALSE(b.found) << b.summary;
    ExpectAdmissible(b);
  }
  const MatrixFunctionPtr lesson = lesson::LessonClosedLoop(lesson::MakeLessonGainTable(lesson::DefaultLessonNodes()));
  ScheduleSpace space;
  space.names = {"rho"};
  space.lo = Eigen::VectorXd::Zero(1);
  space.hi = Eigen::VectorXd::Ones(1);
  space.rate_lo = Eigen::VectorXd::Constant(1, -0.9);
  space.rate_hi = Eigen::VectorXd::Constant(1, 0.9);
  const FalsifyReport l = Falsify(*lesson, space, {});
  EXPECT_FALSE(l.found) << l.summary;
  ExpectAdmissible(l);
}

TEST(FalsifierTest, RandomAdmissibleSchedulesDecayAtCertifiedRates) {
  // Property: along 300 random admissible periodic schedules (2 to 5
  // waypoints, random dwells) at |q'| <= 28, a rate basis:1/q,q certifies
  // for problems/inverse_mass_oscillator.json, the Floquet growth rate is
  // negative (CVODE on a tenth of them, the midpoint rule on all).
  const LpvProblem p = LoadProblemFile(testing_support::ProblemPath("inverse_mass_oscillator.json"));
  const ScheduleSpace space = ScheduleSpace::FromModel(p.model, 28.0);
  const MatrixFunctionPtr A = MakeFunction(p.model.a(), 1);
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> q(1.0, 5.0), dwell(0.0, 1.0);
  std::uniform_int_distribution<int> count(2, 5);
  double worst = -INFINITY;
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<Eigen::VectorXd> w;
    std::vector<double> d;
    for (int k = count(rng); k > 0; --k) {
      w.push_back(Eigen::VectorXd::Constant(1, q(rng)));
      d.push_back(dwell(rng) < 0.5 ? 0.0 : dwell(rng));
    }
    const PeriodicSchedule s = PeriodicSchedule::Make(space, w, d);
    if (!(s.period > 0.0)) continue;
    const FloquetResult f = trial % 10 == 0 ? FloquetCvode(*A, s, FalsifyOptions{}.cvode) : FloquetMagnus(*A, s, 1e-3);
    ASSERT_TRUE(f.ok) << f.error;
    worst = std::max(worst, f.growth_rate);
  }
  EXPECT_LT(worst, 0.0);
}

TEST(FalsifierTest, FrozenInstabilityIsFoundWithItsAbscissa) {
  // a22(rho) = -1 + 8 rho (1 - rho) peaks at +1 at rho = 1/2: the best
  // schedule is to stay there, growth = the largest abscissa.
  const LpvProblem p = ParseProblem(R"({"format": "lpv-problem/1", "name": "bump",
    "parameters": [{"name": "rho", "min": 0, "max": 1, "rate": 0.5}],
    "A": {"affine": {"1": [[-2, 0], [0, -1]], "rho": [[0, 0], [0, 8]], "rho*rho": [[0, 0], [0, -8]]}}})", "bump");
  const FalsifyReport r = FalsifyModel(p.model, {});
  ASSERT_TRUE(r.found) << r.summary;
  EXPECT_NEAR(r.growth_rate, 1.0, 1e-6);
  ExpectAdmissible(r);
}

// Issue 24 item 9: with every rate 0 the schedules are constant, so the
// search is one waypoint and its growth the frozen abscissa, max Re lambda =
// -4 here for every rho (A = [[-4, 40 + 10 rho], [-1, -4]]: lambda = -4 +-
// i sqrt(40 + 10 rho)). The simulation agrees with it: it follows the
// dominant complex mode (a real start in it beats by |Re v| / |Im v| ~ 6,
// which over the default 10 short periods showed growth +7.9 next to
// Floquet -4.4 on the repro missile), and it stays accurate however far the
// state decays (e^-80 over a 20 s horizon, far below CVODE's atol).
TEST(FalsifierTest, FrozenSchedulesAreConstantAndTheSimulationAgrees) {
  const LpvProblem p = ParseProblem(R"({"format": "lpv-problem/1", "name": "beat",
    "parameters": [{"name": "rho", "min": 0, "max": 1, "rate": 0}],
    "A": {"affine": {"1": [[-4, 40], [-1, -4]], "rho": [[0, 10], [0, 0]]}}})", "beat");
  for (double horizon : {0.0, 20.0}) {
    FalsifyOptions o;
    o.horizon = horizon;
    const FalsifyReport r = FalsifyModel(p.model, o);
    EXPECT_FALSE(r.found) << r.summary;
    EXPECT_NEAR(r.growth_rate, -4.0, 1e-6) << r.summary;
    // The CVODE monodromy (rtol 1e-10) and the simulation of the same
    // equation to the same tolerance: 1e-6 relative is ample.
    EXPECT_NEAR(r.simulated_growth_rate, r.growth_rate, 4e-6) << r.summary;
    EXPECT_EQ(r.schedule.waypoints.size(), 1u) << r.summary;
    EXPECT_NE(r.summary.find("every coordinate frozen"), std::string::npos) << r.summary;
    EXPECT_EQ(r.summary.find("differ in sign"), std::string::npos) << r.summary;
    if (horizon > 0.0) {
      EXPECT_LT(r.states.bottomRows(1)(0, 1), 1e-30);
    }
  }
}

// Issue 24 item 10: a model without parameters (A constant) was refused
// with "A: must be square over the schedule space's coordinates" naming no
// file; its only schedule is constant and its growth max Re(lambda).
TEST(FalsifierTest, ModelsWithoutParametersHaveTheirFrozenGrowth) {
  for (const auto& [a, growth] : {std::pair<std::string, double>{"[[0.5, 1], [0, -1]]", 0.5},
                                  std::pair<std::string, double>{"[[-1, 0], [0, -2]]", -1.0}}) {
    const LpvProblem p = ParseProblem(R"({"format": "lpv-problem/1", "name": "lti", "parameters": [], "A": )" + a + "}",
                                      "lti");
    const FalsifyReport r = FalsifyModel(p.model, {});
    EXPECT_EQ(r.found, growth > 0.0) << r.summary;
    EXPECT_NEAR(r.growth_rate, growth, 1e-8) << r.summary;
    EXPECT_NEAR(r.simulated_growth_rate, growth, 1e-6) << r.summary;
    EXPECT_NE(r.summary.find("no parameters"), std::string::npos) << r.summary;
  }
}

// Issue 24 item 8: a schedule that destabilises the loop at one rate bound is
// admissible at every higher one. Seeded with it, the falsifier at a higher
// rate finds a destabilising schedule whatever its own search does (here
// with no search at all: one waypoint, no random starts), with a growth at
// least the seed's, and the seed itself is kept with its legs (moving no
// faster than it did).
TEST(FalsifierTest, ASeedFromALowerRateStaysDestabilising) {
  const LpvProblem p = LoadProblemFile(testing_support::ProblemPath("pumped_oscillator.json"));
  FalsifyOptions o;
  o.rate = 4.0;
  const FalsifyReport low = FalsifyModel(p.model, o);
  ASSERT_TRUE(low.found) << low.summary;
  FalsifyOptions high;
  high.rate = 6.0;
  high.max_waypoints = 1;  // the search alone can only dwell at one point: never destabilising
  high.random_starts = 0;
  high.seeds = {low.schedule};
  const FalsifyReport seeded = FalsifyModel(p.model, high);
  EXPECT_TRUE(seeded.found) << seeded.summary;
  EXPECT_GE(seeded.growth_rate, low.growth_rate * (1.0 - 1e-6)) << seeded.summary;
  high.seeds.clear();
  EXPECT_FALSE(FalsifyModel(p.model, high).found);
  // A leg faster than the bounds allow is not admissible.
  const ScheduleSpace space = ScheduleSpace::FromModel(p.model, 4.0);
  std::vector<double> legs = low.schedule.legs;
  EXPECT_NO_THROW(PeriodicSchedule::MakeWithLegs(space, low.schedule.waypoints, low.schedule.dwells, legs));
  for (double& l : legs) l *= 0.5;
  bool moving = false;
  for (double l : low.schedule.legs) moving = moving || l > 0.0;
  if (moving) {
    EXPECT_THROW(PeriodicSchedule::MakeWithLegs(space, low.schedule.waypoints, low.schedule.dwells, legs), InputError);
  }
}

TEST(FalsifierTest, SameSeedSameAnswerAndBadOptionsRejected) {
  const LpvProblem spring = LoadProblemFile(testing_support::ProblemPath("spring.json"));
  FalsifyOptions o;
  o.seed = 7;
  const FalsifyReport a = FalsifyModel(spring.model, o), b = FalsifyModel(spring.model, o);
  EXPECT_EQ(a.growth_rate, b.growth_rate);
  EXPECT_EQ(a.schedule.period, b.schedule.period);
  EXPECT_EQ(a.evaluations, b.evaluations);
  FalsifyOptions bad;
  bad.max_waypoints = 0;
  EXPECT_THROW(FalsifyModel(spring.model, bad), InputError);
  bad = {};
  bad.rate = -1;
  EXPECT_THROW(FalsifyModel(spring.model, bad), InputError);
  bad = {};
  bad.horizon = -1;
  EXPECT_THROW(FalsifyModel(spring.model, bad), InputError);
}

}  // namespace
}  // namespace lpv
