// Tests of lpv/analysis/l2_gain.h. Closed forms (for LTI systems the bounded
// real lemma is exact, so gamma_lmi is the H-infinity norm):
//  - dx/dt = -a x + b w, z = c x: ||G||_inf = |b c| / a;
//  - G(s) = w^2 / (s^2 + 2 zeta w s + w^2), zeta < 1/sqrt(2):
//    ||G||_inf = 1 / (2 zeta sqrt(1 - zeta^2)).
// Tolerance 1e-6 relative on gamma_lmi (solver tolerance 1e-8, the BRL's
// conditioning); the certified gamma is gamma_lmi (1 + slack) on a
// convexity certificate. For an LPV model the certified gamma must bound the
// H-infinity norm of every frozen system (a necessary condition), and an
// unstable frozen system must give a verified infeasibility certificate.
#include "lpv/analysis/l2_gain.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <complex>

#include "lpv/core/error.h"
#include "lpv/lmi/csdp_solver.h"
#include "lpv/lmi/ipopt_solver.h"
#include "lpv/model/problem_file.h"

namespace lpv {
namespace {

std::vector<std::shared_ptr<LmiSolver>> Backends() {
  return {std::shared_ptr<LmiSolver>(MakeIpoptSolver()), std::shared_ptr<LmiSolver>(MakeCsdpSolver())};
}

MatrixFunctionPtr Const(const Eigen::MatrixXd& m) { return MakeConstantFunction(m, 0); }

// Peak of sigma_max(C (jw - A)^-1 B + D) over a dense log grid.
double FrequencySweepNorm(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& C,
                          const Eigen::MatrixXd& D) {
  double peak = 0.0;
  for (int k = 0; k <= 20000; ++k) {
    const double w = std::pow(10.0, -3.0 + 6.0 * k / 20000.0);
    const Eigen::MatrixXcd M = std::complex<double>(0, w) * Eigen::MatrixXcd::Identity(A.rows(), A.rows()) -
                               A.cast<std::complex<double>>();
    const Eigen::MatrixXcd G = C.cast<std::complex<double>>() * M.partialPivLu().solve(B.cast<std::complex<double>>()) +
                               D.cast<std::complex<double>>();
    peak = std::max(peak, Eigen::JacobiSVD<Eigen::MatrixXcd>(G).singularValues()(0));
  }
  return peak;
}

TEST(L2GainTest, FirstOrderClosedForm) {
  const double a = 2.0, b = 3.0, c = -0.5;
  for (const auto& solver : Backends()) {
    const L2GainReport r = L2Gain(*Const(Eigen::MatrixXd::Constant(1, 1, -a)), *Const(Eigen::MatrixXd::Constant(1, 1, b)),
                                  *Const(Eigen::MatrixXd::Constant(1, 1, c)), *Const(Eigen::MatrixXd::Zero(1, 1)),
                                  ParameterSet(), *solver, {}, true);
    ASSERT_EQ(r.verdict, Verdict::kFeasible) << solver->name() << ": " << r.summary;
    EXPECT_NEAR(r.gamma_lmi, 0.75, 1e-6 * 0.75) << solver->name();
    EXPECT_GE(r.gamma, 0.75);
    // The first slack (1 %) closes: gamma = gamma_lmi (1 + 1e-2) + 1e-12
    // (lpv/analysis/l2_gain.h), to the rounding of that product.
    EXPECT_LE(r.gamma, r.gamma_lmi * (1 + 1e-2) + 1e-11);
    EXPECT_EQ(r.guarantee, CertificateGuarantee::kWholeSetConvexity);
  }
}

TEST(L2GainTest, ResonantSecondOrderClosedForm) {
  const double zeta = 0.2, w = 3.0;
  Eigen::MatrixXd A(2, 2), B(2, 1), C(1, 2);
  A << 0, 1, -w * w, -2 * zeta * w;
  B << 0, w * w;
  C << 1, 0;
  const double expected = 1.0 / (2 * zeta * std::sqrt(1 - zeta * zeta));
  EXPECT_NEAR(FrequencySweepNorm(A, B, C, Eigen::MatrixXd::Zero(1, 1)), expected, 1e-4 * expected);
  for (const auto& solver : Backends()) {
    const L2GainReport r =
        L2Gain(*Const(A), *Const(B), *Const(C), *Const(Eigen::MatrixXd::Zero(1, 1)), ParameterSet(), *solver, {}, true);
    ASSERT_EQ(r.verdict, Verdict::kFeasible) << solver->name() << ": " << r.summary;
    EXPECT_NEAR(r.gamma_lmi, expected, 1e-6 * expected) << solver->name();
  }
}

TEST(L2GainTest, ParameterDependentBoundCoversEveryFrozenSystem) {
  const LpvProblem p = LoadProblemFile(std::string(LPV_SOURCE_DIR) + "/problems/spring.json");
  auto solver = MakeIpoptSolver();
  double frozen_peak = 0.0;
  for (double rho = 0.0; rho <= 1.0 + 1e-12; rho += 0.05) {
    const Eigen::VectorXd r = Eigen::VectorXd::Constant(1, rho);
    frozen_peak = std::max(frozen_peak, FrequencySweepNorm(p.model.a().Evaluate(r), p.model.b().Evaluate(r),
                                                           p.model.c().Evaluate(r), p.model.d().Evaluate(r)));
  }
  for (const char* c : {"constant", "affine"}) {
    L2GainOptions options;
    options.lyapunov = LyapunovClass::Parse(c);
    const L2GainReport r = L2GainModel(p.model, *solver, options);
    ASSERT_EQ(r.verdict, Verdict::kFeasible) << c << ": " << r.summary;
    EXPECT_GE(r.gamma, frozen_peak * (1 - 1e-4)) << c;  // sweep resolution
    EXPECT_GE(r.gamma, r.gamma_lmi);
  }
}

TEST(L2GainTest, PolytopeWithParameterDependentPOnBothBackends) {
  // problems/polytope_two_vertex.json (no common quadratic Lyapunov
  // function, |alpha'| <= 0.2): the constant class has no bound at all; a
  // homogeneous P(alpha) does, poly:2 no worse than affine, both backends
  // agree, and every bound lies above the largest frozen H-infinity norm.
  const LpvProblem p = LoadProblemFile(std::string(LPV_SOURCE_DIR) + "/problems/polytope_two_vertex.json");
  const auto& A = p.model.a().matrices();
  const auto& Bu = p.model.b();
  double frozen_peak = 0.0;
  for (int k = 0; k <= 20; ++k) {
    const double a1 = k / 20.0;
    frozen_peak = std::max(frozen_peak, FrequencySweepNorm(a1 * A[0] + (1 - a1) * A[1], Bu.matrices().front(),
                                                           p.model.c().matrices().front(), p.model.d().matrices().front()));
  }
  std::vector<double> gammas;
  for (const char* c : {"affine", "poly:2"}) {
    std::vector<double> per_backend;
    for (const auto& solver : Backends()) {
      L2GainOptions options;
      options.lyapunov = LyapunovClass::Parse(c);
      const L2GainReport r = L2GainModel(p.model, *solver, options);
      ASSERT_EQ(r.verdict, Verdict::kFeasible) << c << " " << solver->name() << ": " << r.summary;
      EXPECT_EQ(r.guarantee, CertificateGuarantee::kWholeSetPolya);
      EXPECT_GE(r.gamma_lmi, frozen_peak * (1 - 1e-4)) << c;
      per_backend.push_back(r.gamma_lmi);
    }
    EXPECT_NEAR(per_backend[0], per_backend[1], 1e-6 * per_backend[1]) << c;
    gammas.push_back(per_backend[1]);
  }
  EXPECT_LE(gammas[1], gammas[0] * (1 + 1e-6));  // poly:2 contains affine... times (sum alpha)
  auto solver = MakeIpoptSolver();
  EXPECT_EQ(L2GainModel(p.model, *solver, {}).verdict, Verdict::kInfeasible);
}

TEST(L2GainTest, UnstableSystemHasAVerifiedCertificate) {
  Eigen::MatrixXd A(2, 2);
  A << 0.1, 1, -1, 0.1;  // eigenvalues 0.1 +- i
  for (const auto& solver : Backends()) {
    const L2GainReport r = L2Gain(*Const(A), *Const(Eigen::MatrixXd::Identity(2, 1)),
                                  *Const(Eigen::MatrixXd::Identity(1, 2)), *Const(Eigen::MatrixXd::Zero(1, 1)),
                                  ParameterSet(), *solver, {}, true);
    EXPECT_EQ(r.verdict, Verdict::kInfeasible) << solver->name() << ": " << r.summary;
    EXPECT_TRUE(std::isinf(r.gamma));
  }
}

TEST(L2GainTest, RejectsModelsWithoutChannelsAndBadOptions) {
  auto solver = MakeIpoptSolver();
  const LpvProblem grid = LoadProblemFile(std::string(LPV_SOURCE_DIR) + "/problems/gridded_pitch_axis.json");
  EXPECT_THROW(L2GainModel(grid.model, *solver, {}), InputError);
  // A parameter-dependent P on a polytope whose weights move arbitrarily
  // fast is constant in them (as a box parameter with an unbounded rate):
  // the same certificate as the constant class, said so.
  const LpvProblem poly = ParseProblem(R"({"format": "lpv-problem/1", "name": "fast",
      "A": {"vertices": [[[-1, 0], [0, -2]], [[-2, 1], [0, -1]]]}, "B": [[1], [0]], "C": [[0, 1]]})", "fast");
  L2GainOptions affine;
  affine.lyapunov = LyapunovClass::Parse("affine");
  const L2GainReport fast = L2GainModel(poly.model, *solver, affine);
  const L2GainReport constant = L2GainModel(poly.model, *solver, {});
  EXPECT_EQ(fast.verdict, constant.verdict) << fast.summary;
  EXPECT_EQ(fast.basis.size(), 1u);
  EXPECT_EQ(fast.gamma, constant.gamma);
  EXPECT_NE(fast.summary.find("constant in the weights"), std::string::npos) << fast.summary;
  L2GainOptions bad;
  bad.slack = 0.0;
  EXPECT_THROW(L2GainModel(poly.model, *solver, bad), InputError);
}

}  // namespace
}  // namespace lpv
