// Tests of lpv/synthesis/l2_synthesis_lmi.h: the state-feedback L2 design
// against closed-form and Riccati optima (Doyle, Glover, Khargonekar &
// Francis 1989, by an independent Hamiltonian bisection in
// tests/support/hinf_reference.h), on both LMI backends; the designed gain's
// closed-loop H-infinity norm, computed independently, is below the design
// bound; an unstabilisable plant is proven infeasible; bad input rejected.
#include "lpv/synthesis/l2_synthesis_lmi.h"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "lpv/core/error.h"
#include "lpv/lmi/csdp_solver.h"
#include "lpv/lmi/ipopt_solver.h"
#include "lpv/model/parameter.h"
#include "tests/support/hinf_reference.h"

namespace lpv {
namespace {

using Eigen::MatrixXd;

std::vector<std::shared_ptr<LmiSolver>> Backends() {
  return {std::shared_ptr<LmiSolver>(MakeIpoptSolver()), std::shared_ptr<LmiSolver>(MakeCsdpSolver())};
}

MatrixFunctionPtr Constant(const MatrixXd& m) { return MakeConstantFunction(m, 1); }

// One time-invariant parameter that nothing depends on: an LTI design.
struct Lti {
  ParameterSet parameters{{Parameter("rho", "", 0.0, 1.0, std::nullopt, RateBound::Zero())}};
  LyapunovBasis basis = MakeLyapunovBasis(LyapunovClass::Parse("constant"), parameters);
  std::vector<Eigen::VectorXd> samples{Eigen::VectorXd::Zero(1)};
  std::vector<Eigen::VectorXd> rates = RateVertices(basis, parameters);
};

// z = [C1 x; u]: C = [C1; 0], D = 0, Du = [0; I].
L2Channel Channel(const MatrixXd& B1, const MatrixXd& C1, Eigen::Index m) {
  const Eigen::Index p1 = C1.rows(), n = C1.cols();
  MatrixXd C = MatrixXd::Zero(p1 + m, n), Du = MatrixXd::Zero(p1 + m, m);
  C.topRows(p1) = C1;
  Du.bottomRows(m) = MatrixXd::Identity(m, m);
  return {Constant(B1), Constant(C), Constant(MatrixXd::Zero(p1 + m, B1.cols())), Constant(Du)};
}

MatrixXd Gain(const L2Design& d) { return d.W[0] * d.Y[0].inverse(); }

// x' = -x + w + u, z = [x; u]: with u = -k x the norm is sqrt(1 + k^2) /
// (1 + k), smallest at k = 1: gamma* = 1/sqrt(2). The LMI optimum is the
// solver's to ~1e-8 (its tolerance); 1e-6 relative leaves room.
TEST(L2SynthesisLmiTest, ScalarOptimumHasClosedForm) {
  const Lti lti;
  const MatrixXd one = MatrixXd::Ones(1, 1);
  for (const auto& solver : Backends()) {
    const L2Design d = SolveL2Design(*Constant(-one), *Constant(one), Channel(one, one, 1), lti.basis, lti.samples,
                                     lti.rates, {}, 100.0, 0.05, *solver, {}, {});
    ASSERT_EQ(d.verdict, Verdict::kFeasible) << solver->name() << ": " << d.summary;
    EXPECT_NEAR(d.gamma_lmi, 1.0 / std::sqrt(2.0), 1e-6) << solver->name() << d.summary;
    EXPECT_NEAR(d.gamma_design, 1.05 * d.gamma_lmi, 1e-9);
    // The designed gain meets the design bound (its own norm, in closed form).
    const double k = Gain(d)(0, 0);
    EXPECT_LT(std::sqrt(1.0 + k * k) / (1.0 + k), d.gamma_design) << k;
  }
}

// A lightly damped oscillator, disturbance and control at the force:
// the LMI optimum equals the Riccati optimum, and the designed K's
// closed-loop norm (Hamiltonian bisection) is below gamma_c. 1e-5
// relative: both solvers stop within ~1e-7 of the optimum, and the
// bisection is exact to 1e-9.
TEST(L2SynthesisLmiTest, TwoStateOptimumMatchesTheRiccatiCondition) {
  const Lti lti;
  MatrixXd A(2, 2), B1(2, 1), B2(2, 1), C1(1, 2);
  A << 0, 1, -2, -0.2;
  B1 << 0, 1;
  B2 << 0.5, 1;
  C1 << 1, 0.3;
  const double reference = testing::StateFeedbackHinfOptimum(A, B1, B2, C1);
  for (const auto& solver : Backends()) {
    const L2Design d = SolveL2Design(*Constant(A), *Constant(B2), Channel(B1, C1, 1), lti.basis, lti.samples,
                                     lti.rates, {}, 1e3, 0.05, *solver, {}, {});
    ASSERT_EQ(d.verdict, Verdict::kFeasible) << solver->name() << ": " << d.summary;
    EXPECT_NEAR(d.gamma_lmi, reference, 1e-5 * reference) << solver->name();
    const MatrixXd K = Gain(d);
    MatrixXd Ccl(2, 2);
    Ccl << C1, -K;
    const double achieved = testing::HinfNorm(A - B2 * K, B1, Ccl);
    EXPECT_LT(achieved, d.gamma_design) << solver->name();
    EXPECT_GT(achieved, reference * (1.0 - 1e-6)) << solver->name();  // no gain beats the optimum
  }
}

// x1' = x1 (unstable, no input), x2' = -x2 + u: no gain bounds anything.
TEST(L2SynthesisLmiTest, UnstabilisablePlantIsProvenInfeasible) {
  const Lti lti;
  MatrixXd A(2, 2), B(2, 1), C1(1, 2);
  A << 1, 0, 0, -1;
  B << 0, 1;
  C1 << 1, 1;
  for (const auto& solver : Backends()) {
    const L2Design d = SolveL2Design(*Constant(A), *Constant(B), Channel(MatrixXd::Ones(2, 1), C1, 1), lti.basis,
                                     lti.samples, lti.rates, {}, 100.0, 0.05, *solver, {}, {});
    EXPECT_EQ(d.verdict, Verdict::kInfeasible) << solver->name() << ": " << d.summary;
    EXPECT_TRUE(d.lmi_verdict.certificate.passed) << d.lmi_verdict.summary;
  }
}

// x1' = x1 unstable and uncontrollable, but neither driven by w nor seen
// in z: the gain w -> z is finite with u = -x2, yet no Y > 0 certifies the
// loop. Both backends must say infeasible for the class (the min-gamma
// problem is solvable on CSDP with a singular Y; the stability problem
// decides), never feasible.
TEST(L2SynthesisLmiTest, UncertifiableUnobservedModeIsInfeasibleOnBothBackends) {
  const Lti lti;
  MatrixXd A(2, 2), B(2, 1), B1(2, 1), C1(1, 2);
  A << 1, 0, 0, -1;
  B << 0, 1;
  B1 << 0, 1;
  C1 << 0, 1;
  for (const auto& solver : Backends()) {
    const L2Design d = SolveL2Design(*Constant(A), *Constant(B), Channel(B1, C1, 1), lti.basis, lti.samples,
                                     lti.rates, {}, 100.0, 0.05, *solver, {}, {});
    EXPECT_EQ(d.verdict, Verdict::kInfeasible) << solver->name() << ": " << d.summary;
    EXPECT_TRUE(d.lmi_verdict.certificate.passed) << d.lmi_verdict.summary;
  }
}

TEST(L2SynthesisLmiTest, RejectsBadInput) {
  const Lti lti;
  const MatrixXd one = MatrixXd::Ones(1, 1);
  const L2Channel good = Channel(one, one, 1);
  auto build = [&](const L2Channel& c, double effort, double gamma, double cap) {
    return BuildL2SynthesisLmi(*Constant(-one), *Constant(one), c, lti.basis, lti.samples, lti.rates, {}, effort,
                               gamma, cap);
  };
  EXPECT_NO_THROW(build(good, 10.0, -1.0, 0.0));
  EXPECT_NO_THROW(build(good, 10.0, 2.0, 5.0));
  L2Channel wrong = good;
  wrong.Du = Constant(MatrixXd::Ones(1, 1));  // z has 2 rows
  EXPECT_THROW(build(wrong, 10.0, -1.0, 0.0), InputError);
  wrong = good;
  wrong.B = nullptr;
  EXPECT_THROW(build(wrong, 10.0, -1.0, 0.0), InputError);
  EXPECT_THROW(build(good, 0.0, -1.0, 0.0), InputError);               // effort bound
  EXPECT_THROW(build(good, 10.0, 0.0, 5.0), InputError);               // gamma 0
  EXPECT_THROW(build(good, 10.0, 2.0, 0.0), InputError);               // no cap
  EXPECT_THROW(build(good, 10.0, std::nan(""), 5.0), InputError);      // NaN gamma
  const auto solver = MakeIpoptSolver();
  EXPECT_THROW(SolveL2Design(*Constant(-one), *Constant(one), good, lti.basis, lti.samples, lti.rates, {}, 10.0, 0.0,
                             *solver, {}, {}),
               InputError);
  EXPECT_THROW(BuildL2SynthesisLmi(*Constant(-one), *Constant(one), good, lti.basis, {}, lti.rates, {}, 10.0, -1.0, 0.0),
               InputError);
}

}  // namespace
}  // namespace lpv
