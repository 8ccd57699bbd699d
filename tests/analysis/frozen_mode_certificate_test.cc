// Tests of lpv/analysis/frozen_mode_certificate.h and its use by Certify
// (issue 24 item 10): an unstable or marginal frozen mode at a sample gives
// an exact infeasibility certificate of the Lyapunov LMI, which passes
// CheckInfeasibilityCertificate at the stability resolution (1e10) where
// the solver's duals did not (a constant A with eigenvalue +0.5 was
// "unknown": certified radius 3.8e9). Independent route: the closed form
// (W = Re(v v*) gives r = 0 exactly, so the radius is limited only by the
// rounding of r), and the verdict of the second solver (CSDP).
#include "lpv/analysis/frozen_mode_certificate.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "lpv/analysis/certify.h"
#include "lpv/analysis/lyapunov_lmi.h"
#include "lpv/lmi/csdp_solver.h"
#include "lpv/lmi/ipopt_solver.h"
#include "lpv/lmi/verdict.h"
#include "lpv/model/problem_file.h"
#include "tests/support/cli_runner.h"

namespace lpv {
namespace {

// The kFeasibility LMI of BuildLyapunovLmi and the frozen-mode Z for it.
CertificateCheck CheckFrozenMode(const MatrixFunction& A, const LyapunovBasis& basis,
                                 const std::vector<Eigen::VectorXd>& samples,
                                 const std::vector<Eigen::VectorXd>& rates, double decay, bool* built) {
  LyapunovLmiOptions o;
  o.form = LyapunovLmiOptions::Form::kFeasibility;
  o.decay_rate = decay;
  const LyapunovLmi lmi = BuildLyapunovLmi(A, basis, samples, rates, o);
  const auto z = FrozenModeCertificate(A, basis, samples, rates, decay);
  *built = z.has_value();
  if (!z) return {};
  EXPECT_EQ(z->size(), lmi.problem.lmis().size());
  return CheckInfeasibilityCertificate(lmi.problem, *z, StabilityVerdictOptions());
}

TEST(FrozenModeCertificateTest, UnstableMarginalAndDecayRateModesAreExcludedExactly) {
  const ParameterSet none(std::vector<Parameter>{});
  const LyapunovBasis constant = MakeLyapunovBasis(LyapunovClass::Parse("constant"), none);
  const std::vector<Eigen::VectorXd> at = {Eigen::VectorXd(0)};
  const std::vector<Eigen::VectorXd> no_rate = {Eigen::VectorXd(0)};
  struct Case {
    Eigen::Matrix2d a;
    double decay;
    bool excluded;
  };
  Eigen::Matrix2d unstable, centre, stable;
  unstable << 0.5, 1, 0, -1;  // real eigenvalue +0.5
  centre << 0, 1, -1, 0;      // +-i: marginal, no strict Lyapunov function
  stable << -1, 2, -2, -1;    // -1 +- 2i
  for (const Case& c : {Case{unstable, 0.0, true}, Case{centre, 0.0, true}, Case{stable, 0.0, false},
                        Case{stable, 1.0, true},    // Re(lambda) + alpha = 0: decay rate 1 not provable
                        Case{stable, 0.999, false}}) {
    const MatrixFunctionPtr A = MakeConstantFunction(c.a, 0);
    bool built = false;
    const CertificateCheck check = CheckFrozenMode(*A, constant, at, no_rate, c.decay, &built);
    EXPECT_EQ(built, c.excluded) << c.a << " decay " << c.decay;
    if (c.excluded) {
      EXPECT_TRUE(check.passed) << check.reason;
      EXPECT_GT(check.certified_radius, 1e13) << check.reason;  // r = 0 up to rounding
    }
  }
}

TEST(FrozenModeCertificateTest, RateTermsCancelForParameterDependentP) {
  // A(rho) = [[-1 + 2 rho, 1], [0, -1]], rho in [0, 1]: eigenvalue +1 at
  // rho = 1. The rate interval [-0.2, 0.5] is asymmetric: the weights 5/7
  // on -0.2 and 2/7 on 0.5 cancel the rate term of an affine or quadratic P.
  Eigen::MatrixXd c0(2, 2), c1(2, 2);
  c0 << -1, 1, 0, -1;
  c1 << 2, 0, 0, 0;  // a11 = -1 + 2 rho: +1 at rho = 1
  const MatrixFunctionPtr A = MakePolynomialFunction({{{0}, c0}, {{1}, c1}}, Eigen::VectorXd::Zero(1),
                                                     Eigen::VectorXd::Ones(1));
  const ParameterSet set({Parameter("rho", "", 0.0, 1.0, std::nullopt, RateBound::Interval(-0.2, 0.5), {0.0, 1.0})});
  for (const char* cls : {"affine", "poly:2"}) {
    const LyapunovBasis basis = MakeLyapunovBasis(LyapunovClass::Parse(cls), set);
    const std::vector<Eigen::VectorXd> samples = {Eigen::VectorXd::Zero(1), Eigen::VectorXd::Ones(1),
                                                  Eigen::VectorXd::Constant(1, 0.5)};
    const std::vector<Eigen::VectorXd> rates = RateVertices(basis, set);
    ASSERT_EQ(rates.size(), 2u);
    bool built = false;
    const CertificateCheck check = CheckFrozenMode(*A, basis, samples, rates, 0.0, &built);
    ASSERT_TRUE(built) << cls;
    EXPECT_TRUE(check.passed) << cls << ": " << check.reason;
  }
}

// Certify itself: the repro's "unknown" on a constant unstable A, and the
// marginal centre, are infeasible with a certificate on both backends.
TEST(FrozenModeCertificateTest, CertifyProvesConstantUnstableAndMarginalLoopsInfeasible) {
  // The constant ones without a solve; the scheduled one (unstable at r = 1)
  // through each backend's solve, then the frozen mode at the worst point.
  for (const char* a : {"[[0.5, 1], [0, -1]]", "[[0, 1], [-1, 0]]", "[[0, 1], [0, 0]]",
                        R"({"affine": {"1": [[-1, 1], [0, -1]], "r": [[2, 0], [0, 0]]}})"}) {
    for (const char* cls : {"constant", "affine"}) {
      const LpvProblem p = ParseProblem(std::string(R"({"format": "lpv-problem/1", "name": "m",
        "parameters": [{"name": "r", "min": 0, "max": 1, "rate": 0.5}], "A": )") + a + "}", "m");
      CertifyOptions o;
      o.lyapunov = LyapunovClass::Parse(cls);
      auto ipopt = MakeIpoptSolver();
      auto csdp = MakeCsdpSolver();
      for (LmiSolver* solver : {ipopt.get(), csdp.get()}) {
        const CertifyReport r = CertifyModel(p.model, *solver, o);
        EXPECT_EQ(r.verdict, Verdict::kInfeasible) << a << " " << cls << " " << solver->name() << ": " << r.summary;
        EXPECT_FALSE(r.infeasibility_certificate.empty()) << a << " " << cls;
      }
    }
  }
}

// A constant A + alpha I that is not Hurwitz is proven infeasible without a
// solve, so a 60-state A = -I (above the solver's size limit) has the exact
// decay-rate bracket [0.999, 1] (closed form: 1, excluded by the strict
// LMI) where the search was refused; an evidence package of such a verdict
// is re-checked by lpv verify (exit 0).
TEST(FrozenModeCertificateTest, ConstantALargerThanTheSolverLimitIsDecidedAndVerifiable) {
  const std::string big = std::string(LPV_SOURCE_DIR) + "/tests/data/minus_identity_60.json";
  const auto s = testing_support::RunLpv("search " + big + " --over decay --quiet --json");
  ASSERT_EQ(s.status, 0) << s.err;
  const nlohmann::json j = nlohmann::json::parse(s.out);
  EXPECT_GT(j["bracket"][0].get<double>(), 0.99);
  EXPECT_LE(j["bracket"][0].get<double>(), 1.0);
  EXPECT_EQ(j["bracket"][1].get<double>(), 1.0);
  EXPECT_EQ(j["solves"].get<int>(), 0);
  const std::string dir = testing_support::ScratchPath("frozen_mode_evidence");
  std::filesystem::remove_all(dir);
  const auto c = testing_support::RunLpv("certify " + big + " --decay 1.5 --evidence " + dir + " --json");
  ASSERT_EQ(c.status, 0) << c.err;
  EXPECT_EQ(nlohmann::json::parse(c.out)["verdict"], "infeasible");
  const auto v = testing_support::RunLpv("verify " + dir);
  EXPECT_EQ(v.status, 0) << v.out << v.err;
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace lpv
