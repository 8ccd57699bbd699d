// Tests of lpv/falsify/nonlinear_falsifier.h and the lesson's nonlinear loop
// (examples/lesson/lesson_falsify.h):
//  - the Markus-Yamabe polytope (every frozen system stable, switching
//    destabilises it, growth >= 1/2: Markus & Yamabe 1960) with a cubic
//    term -beta |x|^2 x: at a tiny amplitude the nonlinear loop grows like
//    its linearisation; at a large one the cubic damping wins; with the
//    opposite sign (softening) a large amplitude diverges;
//  - the schedule optimised on the nonlinear loop grows faster than the
//    linearisation's where the nonlinearity matters;
//  - the lesson's loop at its certified rate 0.9 is never found growing,
//    from any amplitude, also with the schedule optimised on it;
//  - a wrong linearisation, a loop not in deviation coordinates and bad
//    options are rejected; the command.
#include "lpv/falsify/nonlinear_falsifier.h"

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "lpv/core/error.h"
#include "lpv/model/problem_file.h"
#include "examples/lesson/lesson_design.h"
#include "examples/lesson/lesson_falsify.h"
#include "examples/lesson/lesson_lpv.h"
#include "tests/support/cli_runner.h"

namespace lpv {
namespace {

struct Polytope {
  LpvModel model;
  MatrixFunctionPtr A;
  ScheduleSpace space;
};

Polytope MarkusYamabe() {
  const LpvProblem p = LoadProblemFile(testing_support::ProblemPath("catalog/markus_yamabe.json"));
  return {p.model, WeightFunction(p.model.a(), p.model.n_vertices()), ScheduleSpace::FromModel(p.model, std::nan(""))};
}

// x' = A(alpha) x + sign beta |x|^2 x.
NonlinearLoop Cubic(const MatrixFunctionPtr& A, double sign_beta) {
  NonlinearLoop loop;
  loop.states = static_cast<std::size_t>(A->rows());
  loop.linearisation = A;
  loop.rhs = [A, sign_beta](const Eigen::VectorXd& alpha, const double* x, double* xdot) {
    const Eigen::Map<const Eigen::VectorXd> v(x, A->rows());
    Eigen::Map<Eigen::VectorXd>(xdot, A->rows()) = A->Evaluate(alpha) * v + sign_beta * v.squaredNorm() * v;
  };
  return loop;
}

NonlinearFalsifyOptions Options(std::vector<double> amplitudes) {
  NonlinearFalsifyOptions o;
  o.search.horizon = 20.0;
  o.amplitudes = std::move(amplitudes);
  return o;
}

TEST(NonlinearFalsifierTest, TinyAmplitudesGrowLikeTheLinearisationLargeOnesAreDamped) {
  const Polytope my = MarkusYamabe();
  const NonlinearFalsifyReport r = FalsifyNonlinear(Cubic(my.A, -0.1), my.space, Options({1e-9, 10.0}));
  ASSERT_TRUE(r.linearised.found) << r.linearised.summary;
  EXPECT_GE(r.linearised.growth_rate, 0.5);  // the published rate is admissible
  ASSERT_EQ(r.runs.size(), 2u);
  ASSERT_TRUE(r.runs[0].ok) << r.runs[0].message;
  // At |x| <= 1e-9 e^{20 g} ~ 1e-4 the cubic term is 1e-9 of the linear one:
  // the same growth as the linear simulation from the same x(0), to 1e-6.
  EXPECT_NEAR(r.runs[0].growth_rate, r.linearised.simulated_growth_rate, 1e-6);
  EXPECT_TRUE(r.found);
  EXPECT_EQ(r.amplitude, 1e-9);
  // From |x| = 10 the damping -0.1 |x|^2 (-10 /s) dominates the linear
  // growth (~0.5 /s): the state shrinks towards the limit cycle.
  ASSERT_TRUE(r.runs[1].ok) << r.runs[1].message;
  EXPECT_LT(r.runs[1].growth_rate, 0.0);
  EXPECT_LT(r.runs[1].final_norm, 10.0);
  EXPECT_LT(r.linearisation_error, 1e-8);
  // The reported states are the growing run's, from 1e-9 |v|.
  EXPECT_NEAR(r.states(0, 1), 1e-9, 1e-15);
}

TEST(NonlinearFalsifierTest, SofteningLoopDivergesFromALargeAmplitude) {
  const Polytope my = MarkusYamabe();
  const NonlinearFalsifyReport r = FalsifyNonlinear(Cubic(my.A, +0.1), my.space, Options({10.0}));
  ASSERT_EQ(r.runs.size(), 1u);
  EXPECT_TRUE(r.runs[0].diverged) << r.summary;
  EXPECT_TRUE(r.found);
  EXPECT_TRUE(std::isinf(r.growth_rate));
}

// Optimising the schedule on the nonlinear loop: at |x(0)| = 1 the cubic
// damping already matters (growth 0.045 /s along the linearisation's
// schedule, measured), so the schedule that is worst for the linearisation
// is not the nonlinear loop's worst; the refinement must find a faster one
// (measured 0.0493 /s with a period of 3.42 s instead of 3.15 s), never a
// slower one, within its budget, and keep
// the schedule admissible (period within half the horizon). At 1e-9 it
// cannot beat the linearisation's optimum by more than the search's
// accuracy.
TEST(NonlinearFalsifierTest, ScheduleOptimisedOnTheNonlinearLoopGrowsFaster) {
  const Polytope my = MarkusYamabe();
  NonlinearFalsifyOptions o = Options({1e-9, 1.0});
  o.refine_evaluations = 150;
  const NonlinearFalsifyReport r = FalsifyNonlinear(Cubic(my.A, -0.1), my.space, o);
  ASSERT_EQ(r.runs.size(), 2u);
  const NonlinearRun& large = r.runs[1];
  ASSERT_TRUE(large.ok) << large.message;
  EXPECT_TRUE(large.refined) << r.summary;
  EXPECT_GT(large.growth_rate, large.linearised_schedule_growth + 1e-3) << r.summary;
  EXPECT_LE(large.evaluations, 150);
  EXPECT_LE(large.schedule.period, 0.5 * r.linearised.horizon * (1 + 1e-12));
  const NonlinearRun& tiny = r.runs[0];
  EXPECT_GE(tiny.growth_rate, tiny.linearised_schedule_growth);
  EXPECT_LT(tiny.growth_rate, r.linearised.growth_rate + 1e-2) << r.summary;
  // Without refinement the runs keep the linearisation's schedule.
  const NonlinearFalsifyReport plain = FalsifyNonlinear(Cubic(my.A, -0.1), my.space, Options({1.0}));
  EXPECT_FALSE(plain.runs[0].refined);
  EXPECT_NEAR(plain.runs[0].growth_rate, large.linearised_schedule_growth, 1e-9);
  EXPECT_EQ(plain.runs[0].schedule.period, r.linearised.schedule.period);
  o.refine_evaluations = -1;
  EXPECT_THROW(FalsifyNonlinear(Cubic(my.A, -0.1), my.space, o), InputError);
}

// The lesson's table is certified at every rate with a constant P, so no
// schedule within |rho'| <= 0.9 may make its nonlinear loop grow (the cubic
// term stiffens the spring; saturation at |u| = 8 only acts at large x).
TEST(NonlinearFalsifierTest, LessonLoopAtItsCertifiedRateIsNotFalsified) {
  const auto table = std::make_shared<const GainTable>(lesson::MakeLessonGainTable(lesson::DefaultLessonNodes()));
  const NonlinearLoop loop = lesson::LessonNonlinearLoop(table);
  const ScheduleSpace space = ScheduleSpace::FromParameters(lesson::LessonParameters(0.9, {0.0, 1.0}), 0.9);
  NonlinearFalsifyOptions o;
  o.amplitudes = {1e-6, 1.0, 5.0};
  // Seed 3 also optimises the schedule on the nonlinear loop itself.
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    o.search.seed = seed;
    o.refine_evaluations = seed == 3u ? 60 : 0;
    const NonlinearFalsifyReport r = FalsifyNonlinear(loop, space, o);
    EXPECT_FALSE(r.found) << seed << ": " << r.summary;
    ASSERT_EQ(r.runs.size(), 3u);
    for (const NonlinearRun& run : r.runs) {
      EXPECT_TRUE(run.ok) << run.message;
      EXPECT_LT(run.growth_rate, 0.0) << run.amplitude;
    }
  }
}

TEST(NonlinearFalsifierTest, RejectsBadLoopsAndOptions) {
  const Polytope my = MarkusYamabe();
  NonlinearLoop wrong = Cubic(my.A, -0.1);
  wrong.linearisation = Sum(my.A, MakeConstantFunction(0.1 * Eigen::MatrixXd::Identity(2, 2), my.A->dims()));
  EXPECT_THROW(FalsifyNonlinear(wrong, my.space, Options({1e-3})), InputError);
  NonlinearLoop offset = Cubic(my.A, -0.1);
  offset.rhs = [](const Eigen::VectorXd&, const double* x, double* xdot) {
    xdot[0] = -x[0] + 1.0;  // equilibrium at x = (1, 0), not 0
    xdot[1] = -x[1];
  };
  offset.linearisation = MakeConstantFunction(-Eigen::MatrixXd::Identity(2, 2), my.A->dims());
  EXPECT_THROW(FalsifyNonlinear(offset, my.space, Options({1e-3})), InputError);
  EXPECT_THROW(FalsifyNonlinear(Cubic(my.A, -0.1), my.space, Options({})), InputError);
  EXPECT_THROW(FalsifyNonlinear(Cubic(my.A, -0.1), my.space, Options({-1.0})), InputError);
  EXPECT_THROW(FalsifyNonlinear(NonlinearLoop{}, my.space, Options({1.0})), InputError);
}

TEST(NonlinearFalsifierTest, CommandFalsifiesTheLessonLoop) {
  const auto r = testing_support::RunLpv("falsify lesson --amplitudes 0.01,2 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_FALSE(j["found"].get<bool>());
  EXPECT_EQ(j["runs"].size(), 2u);
  EXPECT_EQ(j["rate"], 0.9);
  EXPECT_LT(j["growth_rate"].get<double>(), 0.0);
  EXPECT_EQ(testing_support::RunLpv("falsify " + testing_support::ProblemPath("spring.json") + " --amplitudes 1").status, 2);
  EXPECT_EQ(testing_support::RunLpv("falsify lesson --amplitudes 0").status, 2);
  EXPECT_EQ(testing_support::RunLpv("falsify lesson --table " + testing_support::ProblemPath("gridded_pitch_axis_table.json")).status, 2);
}

}  // namespace
}  // namespace lpv
