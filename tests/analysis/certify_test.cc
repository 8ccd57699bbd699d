// Tests of lpv/analysis/certify.h: verdicts on families whose answers are
// known, on both LMI backends (Ipopt, the product's solver, and CSDP, the
// second opinion), with the kind of guarantee each verdict carries.
//
// The two-vertex family A1 = [[0, 1], [-1, -0.4]], A2 = [[0, 1], [-4, -1.2]]
// (problems/polytope_two_vertex.json) is Hurwitz at every convex
// combination but has no common quadratic Lyapunov function, so:
//  - constant P: infeasible, with a verified certificate;
//  - rho time-invariant (rate 0): a parameter-dependent P exists
//    (robust stability of a segment of Hurwitz matrices, with P(rho)
//    polynomial); poly:2 certifies it;
//  - very fast rho (rate 100): an affine P is forced to be nearly constant,
//    and the verdict is infeasible again.
#include "lpv/analysis/certify.h"

#include <gtest/gtest.h>

#include <memory>

#include "lpv/analysis/closed_loop.h"
#include "lpv/core/error.h"
#include "lpv/lmi/csdp_solver.h"
#include "lpv/lmi/ipopt_solver.h"
#include "lpv/model/problem_file.h"
#include "lpv/schedule/gain_table.h"

namespace lpv {
namespace {

std::vector<std::shared_ptr<LmiSolver>> Backends() {
  return {std::shared_ptr<LmiSolver>(MakeIpoptSolver()), std::shared_ptr<LmiSolver>(MakeCsdpSolver())};
}

Eigen::MatrixXd A1() { return (Eigen::MatrixXd(2, 2) << 0, 1, -1, -0.4).finished(); }
Eigen::MatrixXd A2() { return (Eigen::MatrixXd(2, 2) << 0, 1, -4, -1.2).finished(); }

// A(rho) = (1 - rho) A1 + rho A2, rho in [0, 1].
MatrixFunctionPtr Segment() {
  return MakePolynomialFunction({{{0}, A1()}, {{1}, A2() - A1()}}, Eigen::VectorXd::Zero(1),
                                Eigen::VectorXd::Ones(1));
}

ParameterSet Rho(RateBound rate) {
  return ParameterSet({Parameter("rho", "", 0.0, 1.0, std::nullopt, rate)});
}

CertifyOptions Options(const char* lyapunov) {
  CertifyOptions o;
  o.lyapunov = LyapunovClass::Parse(lyapunov);
  return o;
}

TEST(CertifyTest, NoCommonQuadraticLyapunovFunctionIsProvenInfeasible) {
  const LpvProblem problem = LoadProblemFile(std::string(LPV_SOURCE_DIR) + "/problems/polytope_two_vertex.json");
  for (const auto& solver : Backends()) {
    const CertifyReport r = CertifyModel(problem.model, *solver, Options("constant"));
    EXPECT_EQ(r.verdict, Verdict::kInfeasible) << solver->name() << ": " << r.summary;
    EXPECT_TRUE(r.lmi_verdict.certificate.passed) << r.lmi_verdict.summary;
    EXPECT_TRUE(r.frozen.stable);
    EXPECT_EQ(r.margin, 0.0);
  }
  // The same segment as a parameter model, arbitrarily fast: the same answer.
  for (const auto& solver : Backends()) {
    const CertifyReport r = Certify(*Segment(), Rho(RateBound()), *solver, Options("affine"), true);
    EXPECT_EQ(r.verdict, Verdict::kInfeasible) << solver->name() << ": " << r.summary;
    EXPECT_EQ(r.basis.size(), 1u);  // an unbounded rate leaves P constant
  }
}

TEST(CertifyTest, TimeInvariantParameterIsCertifiedWithAParameterDependentP) {
  for (const auto& solver : Backends()) {
    const CertifyReport r = Certify(*Segment(), Rho(RateBound::Zero()), *solver, Options("poly:2"));
    ASSERT_EQ(r.verdict, Verdict::kFeasible) << solver->name() << ": " << r.summary;
    EXPECT_EQ(r.guarantee, CertificateGuarantee::kWholeSetRefinement);
    EXPECT_GT(r.margin, 0.0);
    EXPECT_GT(r.p_min, 0.0);
    EXPECT_EQ(r.whole_set.outcome, WholeSetCheck::Outcome::kCertified);
    // V decays at no more than the slowest frozen mode allows.
    EXPECT_LE(r.certified_decay_rate, -r.frozen.worst_abscissa.spectral_abscissa + 1e-12);
  }
}

TEST(CertifyTest, FastVariationDefeatsAnAffineP) {
  for (const auto& solver : Backends()) {
    const CertifyReport r = Certify(*Segment(), Rho(RateBound::Symmetric(100.0)), *solver, Options("affine"));
    EXPECT_EQ(r.verdict, Verdict::kInfeasible) << solver->name() << ": " << r.summary;
    EXPECT_EQ(r.rate_vertices.size(), 2u);
  }
}

TEST(CertifyTest, FrozenInstabilityBetweenSamplesIsFoundAndProven) {
  // a22(rho) = -1 + 8 rho (1 - rho): stable at the grid points 0 and 1,
  // unstable in between. The frozen check's worst point (rho = 1/2, a22 =
  // +1) joins the samples before the first solve (issue 24 item 10), and the
  // frozen mode there proves the LMI infeasible in one round; without it
  // the whole-set check had to find the violation first.
  Eigen::MatrixXd c0 = -Eigen::MatrixXd::Identity(2, 2), c1 = Eigen::MatrixXd::Zero(2, 2), c2 = c1;
  c1(1, 1) = 8.0;
  c2(1, 1) = -8.0;
  const MatrixFunctionPtr A = MakePolynomialFunction({{{0}, c0}, {{1}, c1}, {{2}, c2}},
                                                     Eigen::VectorXd::Zero(1), Eigen::VectorXd::Ones(1));
  const ParameterSet set({Parameter("rho", "", 0.0, 1.0, std::nullopt, RateBound(), {0.0, 1.0})});
  auto solver = MakeIpoptSolver();
  const CertifyReport r = Certify(*A, set, *solver, Options("constant"));
  EXPECT_FALSE(r.frozen.stable);
  EXPECT_EQ(r.verdict, Verdict::kInfeasible) << r.summary;
  EXPECT_EQ(r.rounds, 1);
  ASSERT_EQ(r.samples.size(), 3u);
  EXPECT_NEAR(r.samples.back()(0), 0.5, 1e-12);
  EXPECT_FALSE(r.infeasibility_certificate.empty());
}

TEST(CertifyTest, MultiAffineConstantPUsesVertexConvexity) {
  const LpvProblem problem = LoadProblemFile(std::string(LPV_SOURCE_DIR) + "/problems/spring.json");
  auto solver = MakeIpoptSolver();
  const CertifyReport r = CertifyModel(problem.model, *solver, Options("constant"));
  ASSERT_EQ(r.verdict, Verdict::kFeasible) << r.summary;
  EXPECT_EQ(r.guarantee, CertificateGuarantee::kWholeSetConvexity);
  EXPECT_EQ(r.samples.size(), 2u);
  // The margin is the LMI's at the corners (t*, up to the solver tolerance).
  EXPECT_NEAR(r.margin, r.lmi_margin, 1e-6);
}

// The margin form's solution, verified against the homogeneous conditions
// (not its normalisation I/kappa <= P <= I, which CSDP violates by ~1e-8),
// is verified on both backends, so one solve suffices (the class alone:
// nested_classes off) and the reported margins are the same problem's on
// both. Before, CSDP fell back to the feasibility form (2 solves) and
// reported the margin of a P >= I solution (7.27 instead of 0.163 on the
// polytope). The margins agree to 1e-5 relative: the backends' own optima
// differ by ~1e-8 here.
TEST(CertifyTest, MarginFormIsVerifiedAndAgreesAcrossBackends) {
  const struct {
    const char* file;
    const char* lyapunov;
  } cases[] = {{"/problems/polytope_two_vertex.json", "poly:2"}, {"/problems/affine_two_parameter.json", "affine"}};
  for (const auto& c : cases) {
    const LpvProblem problem = LoadProblemFile(std::string(LPV_SOURCE_DIR) + c.file);
    std::vector<double> margins;
    for (const auto& solver : Backends()) {
      CertifyOptions alone = Options(c.lyapunov);
      alone.nested_classes = false;
      const CertifyReport r = CertifyModel(problem.model, *solver, alone);
      ASSERT_EQ(r.verdict, Verdict::kFeasible) << c.file << " " << solver->name() << ": " << r.summary;
      EXPECT_EQ(r.solves, 1) << c.file << " " << solver->name() << ": the margin form was not verified";
      EXPECT_GT(r.margin, 0.0);
      EXPECT_LE(r.margin, r.lmi_margin * (1.0 + 1e-5)) << c.file << " " << solver->name();
      margins.push_back(r.margin);
    }
    EXPECT_NEAR(margins[0], margins[1], 1e-5 * margins[0]) << c.file;
  }
}

// Issue 24 item 6: the certified figure is the decay rate, and a richer
// class never reports a worse one than a poorer class (its P contains the
// poorer class's): constant <= affine <= poly:2 on each problem, feasible
// whenever a poorer class is. Alone (nested_classes off), poly:2 reports
// less than affine on the gridded pitch loop (0.2875 against 0.3380 1/s
// measured): the cell refinement of a richer P may certify less than its
// samples promise.
TEST(CertifyTest, RicherClassesNeverReportLess) {
  auto solver = MakeIpoptSolver();
  struct Case {
    std::string file, table;
  };
  const std::string data = std::string(LPV_SOURCE_DIR);
  const std::vector<Case> cases = {{"/problems/pumped_oscillator.json", ""},
                                   {"/problems/catalog/rolmip_mass_spring.json", ""},
                                   {"/problems/gridded_pitch_axis.json", "/problems/gridded_pitch_axis_table.json"},
                                   {"/tests/data/missile/missile.json", "/tests/data/missile/missile_affine_table.json"}};
  for (const Case& c : cases) {
    const LpvProblem problem = LoadProblemFile(data + c.file);
    double previous = 0.0;
    bool previous_feasible = false;
    for (const char* lyapunov : {"constant", "affine", "poly:2"}) {
      CertifyReport r;
      if (c.table.empty()) {
        r = CertifyModel(problem.model, *solver, Options(lyapunov));
      } else {
        const MatrixFunctionPtr loop = ClosedLoopFunction(problem.model, GainTable::Load(data + c.table), c.file);
        r = Certify(*loop, problem.model.parameters(), *solver, Options(lyapunov));
      }
      EXPECT_EQ(r.lyapunov.ToString(), lyapunov);
      if (previous_feasible) {
        EXPECT_EQ(r.verdict, Verdict::kFeasible) << c.file << " " << lyapunov;
      }
      EXPECT_GE(r.certified_decay_rate, previous) << c.file << " " << lyapunov << ": " << r.summary;
      previous = std::max(previous, r.certified_decay_rate);
      previous_feasible = previous_feasible || r.verdict == Verdict::kFeasible;
    }
  }
}

TEST(CertifyTest, RejectsBadOptionsAndUnsupportedClasses) {
  const LpvProblem problem = LoadProblemFile(std::string(LPV_SOURCE_DIR) + "/problems/polytope_two_vertex.json");
  auto solver = MakeIpoptSolver();
  // A parameter-dependent P on a polytope whose weights move arbitrarily
  // fast is constant in them, as a box parameter's would be (issue 24 item
  // 7: it was refused): the constant class's certificate, said so.
  const LpvProblem fast = LoadProblemFile(std::string(LPV_SOURCE_DIR) + "/problems/catalog/feasp_polytope.json");
  const CertifyReport affine = CertifyModel(fast.model, *solver, Options("affine"));
  const CertifyReport constant = CertifyModel(fast.model, *solver, Options("constant"));
  EXPECT_EQ(affine.verdict, constant.verdict);
  EXPECT_EQ(affine.basis.size(), 1u);
  EXPECT_NE(affine.method.find("constant in the weights"), std::string::npos) << affine.method;
  CertifyOptions bad;
  bad.decay_rate = -0.1;
  EXPECT_THROW(CertifyModel(problem.model, *solver, bad), InputError);
  bad = {};
  bad.max_rounds = 0;
  EXPECT_THROW(CertifyModel(problem.model, *solver, bad), InputError);
  EXPECT_THROW(Certify(*Segment(), ParameterSet(), *solver, {}), InputError);
}

}  // namespace
}  // namespace lpv
