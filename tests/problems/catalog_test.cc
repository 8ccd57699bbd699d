// The literature catalog (problems/catalog/*.json, each file cites its
// source and holds the published numbers under "reference"), run on both
// LMI backends: Ipopt (the product's solver) and CSDP (the second opinion)
// must reproduce the published numbers and agree on every verdict.
//
// Tolerances: published values printed with 4 decimals are matched to
// 5e-5 (half a unit of the last printed digit); closed forms to the search
// tolerance (1e-3 relative bracket) or 1e-6 where an LMI optimum is compared.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <complex>
#include <limits>
#include <nlohmann/json.hpp>

#include "lpv/analysis/certify.h"
#include "lpv/analysis/l2_gain.h"
#include "lpv/analysis/search.h"
#include "lpv/lmi/csdp_solver.h"
#include "lpv/lmi/ipopt_solver.h"
#include "lpv/model/problem_file.h"

namespace lpv {
namespace {

struct Entry {
  LpvProblem problem;
  nlohmann::json reference;
};

Entry Load(const std::string& name) {
  Entry e{LoadProblemFile(std::string(LPV_SOURCE_DIR) + "/problems/catalog/" + name), {}};
  e.reference = nlohmann::json::parse(e.problem.reference);
  return e;
}

std::vector<std::shared_ptr<LmiSolver>> Backends() {
  return {std::shared_ptr<LmiSolver>(MakeIpoptSolver()), std::shared_ptr<LmiSolver>(MakeCsdpSolver())};
}

double HinfNormBySweep(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& C) {
  double peak = 0.0;
  for (int k = 0; k <= 40000; ++k) {
    const double w = std::pow(10.0, -3.0 + 5.0 * k / 40000.0);
    const Eigen::MatrixXcd M = std::complex<double>(0, w) * Eigen::MatrixXcd::Identity(A.rows(), A.rows()) -
                               A.cast<std::complex<double>>();
    const Eigen::MatrixXcd G = C.cast<std::complex<double>>() * M.partialPivLu().solve(B.cast<std::complex<double>>());
    peak = std::max(peak, Eigen::JacobiSVD<Eigen::MatrixXcd>(G).singularValues()(0));
  }
  return peak;
}

TEST(CatalogTest, RolmipMassSpringQuadraticHinfBound) {
  const Entry e = Load("rolmip_mass_spring.json");
  const double published = e.reference["published"]["gamma_quadratic"];
  const double worst_frozen = e.reference["published"]["gamma_worst_case_frozen"];
  for (const auto& solver : Backends()) {
    const L2GainReport r = L2GainModel(e.problem.model, *solver, {});
    ASSERT_EQ(r.verdict, Verdict::kFeasible) << solver->name() << ": " << r.summary;
    EXPECT_EQ(r.guarantee, CertificateGuarantee::kWholeSetConvexity);
    EXPECT_NEAR(r.gamma_lmi, published, 5e-5) << solver->name();
    EXPECT_GE(r.gamma, r.gamma_lmi);
    // Vertex convexity covers the whole set already at gamma_lmi: the slack
    // is bisected to the solvers' resolution (issue 24 item 7; 2.8713, 1 %
    // above, was reported), within the bisection's tolerance 1e-6.
    EXPECT_LE(r.gamma, r.gamma_lmi * (1.0 + 2e-6)) << solver->name() << ": " << r.summary;
  }
  // The published worst frozen norm, at m1 = 1.5, m2 = 1.25, c0 = 1, by an
  // independent frequency sweep; every bound must lie above it.
  const Eigen::Vector3d corner(1.0 / 1.5, 1.0 / 1.25, 1.0);
  const double peak = HinfNormBySweep(e.problem.model.a().Evaluate(corner), e.problem.model.b().Evaluate(corner),
                                      e.problem.model.c().Evaluate(corner));
  EXPECT_NEAR(peak, worst_frozen, 5e-5);
}

// The closed loop of lpvtools_tan_hang_chai.json at p, rebuilt here from the
// formulas in its reference (so a transcription error in the file fails).
void TanHangChaiLoop(double p, Eigen::MatrixXd* A, Eigen::MatrixXd* B, Eigen::MatrixXd* C) {
  const double tau = std::sqrt(133.6 - 16.8 * p), K = std::sqrt(4.8 * p - 8.6);
  const double kp = (2 * 0.7 * 0.25 * tau - 1) / K, ki = 0.25 * 0.25 * tau / K;
  const double a = 0.25 / 12, b = 0.25, g = 1.1;  // Td = 0.5: a = Td^2/12, b = Td/2; Delta = 0.1
  // u_p = g (x_C + kp (d - K x_G)) drives the Pade block (x_T1' = x_T2,
  // x_T2' = -x_T1/a - b x_T2/a + u_p, output u_p - (2b/a) x_T2) and G.
  const Eigen::RowVector4d up(-g * kp * K, 0, 0, g);
  *A = Eigen::MatrixXd::Zero(4, 4);
  *B = Eigen::MatrixXd::Zero(4, 1);
  A->row(0) = (Eigen::RowVector4d(-1, 0, -2 * b / a, 0) + up) / tau;
  (*B)(0, 0) = g * kp / tau;
  A->row(1) << 0, 0, 1, 0;
  A->row(2) = Eigen::RowVector4d(0, -1 / a, -b / a, 0) + up;
  (*B)(2, 0) = g * kp;
  A->row(3) << -ki * K, 0, 0, 0;
  (*B)(3, 0) = ki;
  *C = Eigen::MatrixXd::Zero(1, 4);
  (*C)(0, 0) = -K;
}

TEST(CatalogTest, LpvtoolsRateBoundedGainWithBasisFunctions) {
  const Entry e = Load("lpvtools_tan_hang_chai.json");
  for (double p : {2.0, 3.0, 4.0, 5.0, 6.0, 7.0}) {
    Eigen::MatrixXd A, B, C;
    TanHangChaiLoop(p, &A, &B, &C);
    const Eigen::VectorXd rho = Eigen::VectorXd::Constant(1, p);
    EXPECT_LT((e.problem.model.a().Evaluate(rho) - A).norm(), 1e-12) << p;
    EXPECT_LT((e.problem.model.b().Evaluate(rho) - B).norm(), 1e-12) << p;
    EXPECT_LT((e.problem.model.c().Evaluate(rho) - C).norm(), 1e-12) << p;
  }
  // The published figures are lpvnorm's bounded real lemma at the six grid
  // points: so is gamma_lmi after the first round. They are the values of
  // the feasible points LPVTools' LMI solver returned, upper bounds of the
  // optimum, and lie 0.06 % and 0.17 % above the optimum both backends
  // find (measured): accepted from 0.3 % below to half a printed digit above.
  const double arbitrary = e.reference["published"]["gamma_arbitrary_rate"];
  const double rate_bounded = e.reference["published"]["gamma_rate_0_1_basis"];
  std::vector<double> found;
  for (const auto& solver : Backends()) {
    L2GainOptions constant;
    const L2GainReport c = L2GainModel(e.problem.model, *solver, constant);
    ASSERT_TRUE(std::isfinite(c.gamma_lmi)) << solver->name() << ": " << c.summary;
    EXPECT_GT(c.gamma_lmi, arbitrary * (1 - 3e-3)) << solver->name();
    EXPECT_LT(c.gamma_lmi, arbitrary + 5e-5) << solver->name();
    // A constant P also passes the whole-set check of the interpolated loop.
    EXPECT_EQ(c.verdict, Verdict::kFeasible) << c.summary;
    L2GainOptions basis;
    basis.lyapunov = LyapunovClass::Parse("basis:p,p^2,1/p,sqrt(p)");
    basis.max_rounds = 1;
    // Only the grid-point optimum is compared; the interpolated loop's
    // whole-set check with this P does not close (docs/catalog.md) and is skipped.
    basis.whole_set.max_cells = 1;
    const L2GainReport b = L2GainModel(e.problem.model, *solver, basis);
    ASSERT_TRUE(std::isfinite(b.gamma_lmi)) << solver->name() << ": " << b.summary;
    EXPECT_GT(b.gamma_lmi, rate_bounded * (1 - 3e-3)) << solver->name();
    EXPECT_LT(b.gamma_lmi, rate_bounded + 5e-5) << solver->name();
    found.push_back(b.gamma_lmi);
  }
  EXPECT_NEAR(found[0], found[1], 1e-5 * found[1]);
}

// The rate-bounded bound with the basis over the whole interpolated loop
// (the gridded model interpolates between the grid points): the
// refinement's first-order cell bounds do not close (0 cells certified
// within the budget), the second-order ones do (measured: 4097 cells). The
// whole-set gamma is an upper bound, so at least the grid-point optimum.
TEST(CatalogTest, LpvtoolsRateBoundedGainHoldsOverTheWholeLoopBySecondOrderBounds) {
  const Entry e = Load("lpvtools_tan_hang_chai.json");
  auto solver = MakeIpoptSolver();
  L2GainOptions basis;
  basis.lyapunov = LyapunovClass::Parse("basis:p,p^2,1/p,sqrt(p)");
  // 1 % in gamma: each bisection step costs a refinement of ~4000-8000
  // cells here.
  basis.gamma_tolerance = 1e-2;
  const L2GainReport r = L2GainModel(e.problem.model, *solver, basis);
  ASSERT_EQ(r.verdict, Verdict::kFeasible) << r.summary;
  EXPECT_EQ(r.guarantee, CertificateGuarantee::kWholeSetRefinement) << r.summary;
  EXPECT_GE(r.gamma, r.gamma_lmi);
  EXPECT_GE(r.gamma_lmi, double(e.reference["published"]["gamma_rate_0_1_basis"]) * (1 - 3e-3));
  EXPECT_LT(r.whole_set.cells, 100000);
  // The slack grew tenfold per round to 1 (gamma_c = 2 gamma_lmi); the
  // bisection after it finds a smaller certified gamma (measured 1.5487
  // against 2.8814), and without it gamma_c is 2 gamma_lmi. With the cell
  // refinement it takes refinement_tighten_steps (default 3; issue 24 item
  // 10: 20 steps of up to 200000 cells took 13.7 min on the ROLMIP
  // mass-spring with an affine P); more steps never certify a larger gamma.
  L2GainOptions more = basis;
  more.refinement_tighten_steps = 8;
  const L2GainReport t = L2GainModel(e.problem.model, *solver, more);
  ASSERT_EQ(t.verdict, Verdict::kFeasible) << t.summary;
  EXPECT_LE(t.gamma, r.gamma);
  EXPECT_GE(t.gamma, t.gamma_lmi);
  L2GainOptions untightened = basis;
  untightened.refinement_tighten_steps = 0;
  const L2GainReport u = L2GainModel(e.problem.model, *solver, untightened);
  ASSERT_EQ(u.verdict, Verdict::kFeasible) << u.summary;
  EXPECT_NEAR(u.gamma, 2.0 * u.gamma_lmi, 1e-9 * u.gamma);
  EXPECT_LT(r.gamma, 0.9 * u.gamma) << r.summary;
  L2GainOptions first_order = basis;
  first_order.whole_set.second_order = false;
  first_order.whole_set.max_cells = 20000;
  first_order.max_rounds = 1;
  const L2GainReport f = L2GainModel(e.problem.model, *solver, first_order);
  EXPECT_NE(f.verdict, Verdict::kFeasible) << f.summary;
  EXPECT_EQ(f.whole_set.certified_cells, 0) << f.summary;
}

TEST(CatalogTest, FrozenStableTimeVaryingUnstableSystemsHaveNoCertificate) {
  for (const char* name : {"markus_yamabe.json", "vinograd.json"}) {
    const Entry e = Load(name);
    for (const auto& solver : Backends()) {
      const CertifyReport r = CertifyModel(e.problem.model, *solver, {});
      EXPECT_TRUE(r.frozen.stable) << name;
      EXPECT_EQ(r.verdict, Verdict::kInfeasible) << name << " " << solver->name() << ": " << r.summary;
      EXPECT_TRUE(r.lmi_verdict.certificate.passed) << name;
    }
  }
  const Entry my = Load("markus_yamabe.json");
  const auto& v = my.problem.model.a().matrices();
  // A(p) is affine in p: the average of the vertices is A0 = A(0), and the
  // trace is -1/2 everywhere (the sum of the published eigenvalues).
  Eigen::MatrixXd mean = Eigen::MatrixXd::Zero(2, 2);
  for (const Eigen::MatrixXd& m : v) {
    mean += m / static_cast<double>(v.size());
    EXPECT_NEAR(m.trace(), -0.5, 1e-12);
  }
  EXPECT_NEAR(mean(0, 0), -0.25, 1e-12);
}

TEST(CatalogTest, PairWithoutCommonQuadraticLyapunovFunction) {
  const Entry e = Load("two_matrices_no_cqlf.json");
  const auto& v = e.problem.model.a().matrices();
  // Shorten-Narendra: A1 A2 has a negative real eigenvalue -> no CQLF.
  const Eigen::VectorXcd ev = (v[0] * v[1]).eigenvalues();
  bool negative_real = false;
  for (Eigen::Index k = 0; k < ev.size(); ++k) {
    negative_real = negative_real || (std::abs(ev(k).imag()) < 1e-12 && ev(k).real() < 0);
  }
  ASSERT_TRUE(negative_real);
  for (const auto& solver : Backends()) {
    const CertifyReport r = CertifyModel(e.problem.model, *solver, {});
    EXPECT_TRUE(r.frozen.stable);
    EXPECT_NEAR(r.frozen.worst_abscissa.spectral_abscissa, -1.0, 1e-9);
    EXPECT_EQ(r.verdict, Verdict::kInfeasible) << solver->name() << ": " << r.summary;
  }
}

TEST(CatalogTest, IntervalStiffnessQuadraticLimitAndTimeInvariantCertificate) {
  const Entry e = Load("interval_stiffness_oscillator.json");
  const double beta_q = e.reference["published"]["beta_quadratic"];
  const double s_star = beta_q / 6.0;
  SearchOptions options;
  options.tolerance = 1e-3;
  for (const auto& solver : Backends()) {
    const SearchResult r = SearchModel(e.problem.model, *solver, SearchTarget::Parse("range:k"), options);
    ASSERT_TRUE(r.has_certified && r.has_not_certified) << r.summary;
    EXPECT_LE(r.certified, s_star * (1 + 1e-6)) << solver->name();
    EXPECT_GE(r.not_certified, s_star * (1 - 1e-6)) << solver->name();
    EXPECT_LE(r.not_certified - r.certified, 1e-3 * r.not_certified + 1e-12);
  }
  // Time-invariant stiffness: stable for every beta; poly:2 certifies beta = 6.
  const Parameter& k = e.problem.model.parameters()[0];
  const ParameterSet frozen({Parameter(k.name(), k.unit(), k.min(), k.max(), k.nominal(), RateBound::Zero())});
  CertifyOptions poly;
  poly.lyapunov = LyapunovClass::Parse("poly:2");
  for (const auto& solver : Backends()) {
    const CertifyReport r = Certify(*MakeFunction(e.problem.model.a(), 1), frozen, *solver, poly);
    EXPECT_EQ(r.verdict, Verdict::kFeasible) << solver->name() << ": " << r.summary;
  }
}

TEST(CatalogTest, FeaspPolytopeIsQuadraticallyStableUpToItsSlowestMode) {
  const Entry e = Load("feasp_polytope.json");
  double slowest = -std::numeric_limits<double>::infinity();  // the largest real part
  for (const Eigen::MatrixXd& m : e.problem.model.a().matrices()) {
    slowest = std::max(slowest, m.eigenvalues().real().maxCoeff());
  }
  SearchOptions options;
  options.tolerance = 1e-3;
  for (const auto& solver : Backends()) {
    const CertifyReport c = CertifyModel(e.problem.model, *solver, {});
    EXPECT_EQ(c.verdict, Verdict::kFeasible) << solver->name() << ": " << c.summary;
    const SearchResult d = SearchModel(e.problem.model, *solver, SearchTarget::Parse("decay"), options);
    ASSERT_TRUE(d.has_certified) << d.summary;
    // No decay beyond the slowest frozen mode, and the certificate gets to
    // within the search tolerance of it (tight: published note).
    EXPECT_LE(d.certified, -slowest);
    EXPECT_GE(d.certified, -slowest * (1 - 2e-3)) << solver->name();
  }
}

}  // namespace
}  // namespace lpv
