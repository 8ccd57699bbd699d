// Certification with user basis functions (LPVTools-style P(rho) = P_0 +
// sum_k f_k(rho) P_k, `basis:f1,...`), on both LMI backends.
//
// problems/inverse_mass_oscillator.json: x'' = -q x - 0.5 q x' with the
// inverse mass q = 1/m in [1, 5] and |q'| <= 25. Its energy x^2 + v^2 / q
// is rational in q, so a basis containing 1/q fits it where polynomials do
// not: with three terms each, basis:1/q,q certifies the rate 25 and poly:2
// is proven infeasible at the samples (measured: poly:2 certifies up to
// 20.9, basis:1/q,q up to 28.75; docs/catalog.md).
#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include <memory>

#include "lpv/analysis/certify.h"
#include "lpv/analysis/l2_gain.h"
#include "lpv/core/error.h"
#include "lpv/lmi/csdp_solver.h"
#include "lpv/lmi/ipopt_solver.h"
#include "lpv/model/problem_file.h"
#include "tests/support/cli_runner.h"

namespace lpv {
namespace {

std::vector<std::shared_ptr<LmiSolver>> Backends() {
  return {std::shared_ptr<LmiSolver>(MakeIpoptSolver()), std::shared_ptr<LmiSolver>(MakeCsdpSolver())};
}

CertifyOptions Options(const char* lyapunov) {
  CertifyOptions o;
  o.lyapunov = LyapunovClass::Parse(lyapunov);
  return o;
}

LpvProblem Oscillator() {
  return LoadProblemFile(testing_support::ProblemPath("inverse_mass_oscillator.json"));
}

double MinEigenvalue(const Eigen::MatrixXd& m) {
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(0.5 * (m + m.transpose())).eigenvalues()(0);
}

TEST(BasisCertificationTest, RationalBasisCertifiesWherePolynomialOfTheSameSizeCannot) {
  const LpvProblem problem = Oscillator();
  for (const auto& solver : Backends()) {
    const CertifyReport poly = CertifyModel(problem.model, *solver, Options("poly:2"));
    EXPECT_EQ(poly.verdict, Verdict::kInfeasible) << solver->name() << ": " << poly.summary;
    EXPECT_TRUE(poly.lmi_verdict.certificate.passed);

    const CertifyReport r = CertifyModel(problem.model, *solver, Options("basis:1/q,q"));
    ASSERT_EQ(r.verdict, Verdict::kFeasible) << solver->name() << ": " << r.summary;
    EXPECT_EQ(r.guarantee, CertificateGuarantee::kWholeSetRefinement);
    ASSERT_EQ(r.P.size(), 3u);
    // Independently of the refinement and of the basis code: with U the
    // certificate in the user's terms, P(q) = U0 + U1/q + U2 q and
    // -(A'P + PA + U1 (-q'/q^2) + U2 q') at both rate vertices, on 2001
    // points of [1, 5]. The refinement proves lambda_min >= margin between
    // them; the points must show it (up to 1e-9 for rounding).
    const std::vector<Eigen::MatrixXd> U = r.basis.UserForm(r.P);
    for (int k = 0; k <= 2000; ++k) {
      const double q = 1.0 + 4.0 * k / 2000.0;
      Eigen::MatrixXd A(2, 2);
      A << 0, 1, -q, -0.5 * q;
      const Eigen::MatrixXd P = U[0] + U[1] / q + U[2] * q;
      EXPECT_GT(MinEigenvalue(P), r.p_min - 1e-9);
      for (double rate : {-25.0, 25.0}) {
        const Eigen::MatrixXd dP = rate * (-U[1] / (q * q) + U[2]);
        EXPECT_GE(MinEigenvalue(-(A.transpose() * P + P * A + dP)), r.margin - 1e-9) << q << " " << rate;
      }
    }
  }
}

TEST(BasisCertificationTest, TheSameFunctionSpaceGivesTheSameOptimum) {
  // basis:q spans what affine spans (affine uses (q - 3) / 2), so the
  // margin LMI has the same optimum; Ipopt's tolerance (1e-8 on the margin
  // problem's complementarity) bounds the difference.
  const std::string text = R"({"format": "lpv-problem/1", "name": "slow",
    "parameters": [{"name": "q", "min": 1, "max": 5, "nominal": 1, "rate": 5}],
    "A": {"affine": {"1": [[0, 1], [0, 0]], "q": [[0, 0], [-1, -0.5]]}}})";
  const LpvProblem slow = ParseProblem(text, "slow");
  std::unique_ptr<LmiSolver> solver = MakeIpoptSolver();
  const CertifyReport affine = CertifyModel(slow.model, *solver, Options("affine"));
  const CertifyReport basis = CertifyModel(slow.model, *solver, Options("basis:q"));
  ASSERT_EQ(affine.verdict, Verdict::kFeasible) << affine.summary;
  ASSERT_EQ(basis.verdict, Verdict::kFeasible) << basis.summary;
  EXPECT_NEAR(basis.lmi_margin, affine.lmi_margin, 1e-6 * std::max(1.0, affine.lmi_margin));
}

TEST(BasisCertificationTest, L2GainWithABasisMatchesTheEqualPolynomialClass) {
  // problems/spring.json: basis:rho,rho^2 spans poly:2's functions; the
  // bounded real lemma's optimum agrees to the solvers' tolerance (measured
  // 1e-13 apart with Ipopt), on both backends. A basis that spans more
  // (1/(1+rho) added) can only lower the optimum.
  const LpvProblem spring = LoadProblemFile(testing_support::ProblemPath("spring.json"));
  for (const auto& solver : Backends()) {
    L2GainOptions poly, basis;
    poly.lyapunov = LyapunovClass::Parse("poly:2");
    basis.lyapunov = LyapunovClass::Parse("basis:rho,rho^2");
    const L2GainReport p = L2GainModel(spring.model, *solver, poly);
    const L2GainReport b = L2GainModel(spring.model, *solver, basis);
    ASSERT_EQ(p.verdict, Verdict::kFeasible) << p.summary;
    ASSERT_EQ(b.verdict, Verdict::kFeasible) << b.summary;
    EXPECT_NEAR(b.gamma_lmi, p.gamma_lmi, 1e-6 * p.gamma_lmi) << solver->name();
    L2GainOptions wider;
    wider.lyapunov = LyapunovClass::Parse("basis:rho,rho^2,1/(1+rho)");
    const L2GainReport w = L2GainModel(spring.model, *solver, wider);
    ASSERT_EQ(w.verdict, Verdict::kFeasible) << w.summary;
    EXPECT_LE(w.gamma_lmi, p.gamma_lmi * (1 + 1e-6)) << solver->name();
  }
}

TEST(BasisCertificationTest, BadBasisFunctionsAreInputErrors) {
  const LpvProblem problem = Oscillator();
  std::unique_ptr<LmiSolver> solver = MakeIpoptSolver();
  EXPECT_THROW(CertifyModel(problem.model, *solver, Options("basis:1/(q-2)")), InputError);
  EXPECT_THROW(CertifyModel(problem.model, *solver, Options("basis:rho")), InputError);
  const LpvProblem polytope = LoadProblemFile(testing_support::ProblemPath("polytope_two_vertex.json"));
  EXPECT_THROW(CertifyModel(polytope.model, *solver, Options("basis:alpha1")), InputError);
  // The CLI reports them with status 2 and the reason.
  const auto r = testing_support::RunLpv("certify " + testing_support::ProblemPath("inverse_mass_oscillator.json") +
                                         " --lyapunov 'basis:1/(q-2)'");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("not defined and bounded"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace lpv
