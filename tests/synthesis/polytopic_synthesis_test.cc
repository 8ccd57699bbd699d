// Tests of lpv/synthesis/polytopic_synthesis.h: vertex-gain synthesis on
// polytopes with a constant Y, verified here once more, independently of
// the library's own checks (frozen closed-loop eigenvalues and the
// Lyapunov inequality with P = Y^-1 on a fine grid of the segment), on both
// LMI backends; infeasible only with a verified certificate; a plant that
// loses its control authority inside the polytope is never reported
// feasible; bad input rejected.
#include "lpv/synthesis/polytopic_synthesis.h"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <gtest/gtest.h>

#include <memory>
#include <nlohmann/json.hpp>

#include "lpv/core/error.h"
#include "lpv/lmi/csdp_solver.h"
#include "lpv/lmi/ipopt_solver.h"
#include "lpv/model/problem_file.h"
#include "tests/support/cli_runner.h"

namespace lpv {
namespace {

using Eigen::MatrixXd;

std::vector<std::shared_ptr<LmiSolver>> Backends() {
  return {std::shared_ptr<LmiSolver>(MakeIpoptSolver()), std::shared_ptr<LmiSolver>(MakeCsdpSolver())};
}

LpvProblem Example() {
  return LoadProblemFile(testing_support::ProblemPath("synthesis/polytope_two_vertex_control.json"));
}

LpvProblem TwoVertex(const std::string& a, const std::string& bu) {
  return ParseProblem(R"({"format": "lpv-problem/1", "name": "two vertex", "A": )" + a + R"(, "Bu": )" + bu + "}",
                      "two vertex");
}

// On alpha = (1 - s, s), s = 0, 0.005, ..., 1: A(alpha) - Bu(alpha)
// K(alpha) is Hurwitz with abscissa below -decay, and -(A_cl' P + P A_cl +
// 2 decay P) > 0 for P = Y^-1.
void ExpectStableOnTheSegment(const LpvModel& model, const SynthesisReport& r, double decay) {
  ASSERT_EQ(r.K.size(), 2u);
  ASSERT_EQ(r.Y.size(), 1u);
  const MatrixXd P = r.Y[0].inverse();
  for (int k = 0; k <= 200; ++k) {
    const double s = k / 200.0;
    const Eigen::Vector2d alpha(1.0 - s, s);
    const MatrixXd Acl = model.a().EvaluateWeights(alpha) -
                         model.bu().EvaluateWeights(alpha) * ((1.0 - s) * r.K[0] + s * r.K[1]);
    EXPECT_LT(Eigen::EigenSolver<MatrixXd>(Acl).eigenvalues().real().maxCoeff(), -decay) << s;
    const MatrixXd M = -(Acl.transpose() * P + P * Acl + 2.0 * decay * P);
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<MatrixXd>(M).eigenvalues().minCoeff(), 0.0) << s;
  }
}

TEST(PolytopicSynthesisTest, ScheduledEffectivenessIsStabilisedAndVerified) {
  const LpvProblem p = Example();
  for (const auto& solver : Backends()) {
    for (int polya : {0, 1}) {
      SynthesisOptions o;
      o.decay_rate = 0.2;
      o.polya_order = polya;
      const SynthesisReport r = SynthesizeModel(p.model, *solver, o);
      ASSERT_EQ(r.verdict, Verdict::kFeasible) << solver->name() << " d=" << polya << ": " << r.summary;
      EXPECT_EQ(r.closed_loop.guarantee, CertificateGuarantee::kWholeSetPolya);
      EXPECT_TRUE(r.dense.passed);
      EXPECT_EQ(r.table, nullptr);
      EXPECT_TRUE(r.effort_bound_met);
      for (const MatrixXd& K : r.K) {
        EXPECT_LE(Eigen::JacobiSVD<MatrixXd>(K).singularValues()(0), o.effort_bound * (1.0 + 1e-6));
      }
      ExpectStableOnTheSegment(p.model, r, o.decay_rate);
    }
  }
}

// A constant Bu: the closed-loop polytope A_i - Bu K_i is certified by
// CertifyPolytope's own LMI; the backends agree on the design margin to
// 1e-6 relative (both solve the same margin problem to ~1e-8).
TEST(PolytopicSynthesisTest, ConstantInputClosedLoopIsCertifiedByItsOwnLmi) {
  const LpvProblem p = TwoVertex(R"({"vertices": [[[0, 1], [1, -0.5]], [[0, 1], [3, 0.5]]]})", "[[0], [1]]");
  std::vector<double> margins;
  SynthesisOptions o;
  o.effort_bound = 3.0;  // binding, so that t* is below its cap and unique
  for (const auto& solver : Backends()) {
    const SynthesisReport r = SynthesizeModel(p.model, *solver, o);
    ASSERT_EQ(r.verdict, Verdict::kFeasible) << solver->name() << ": " << r.summary;
    EXPECT_EQ(r.closed_loop.guarantee, CertificateGuarantee::kWholeSetPolya) << r.closed_loop.summary;
    EXPECT_GE(r.closed_loop.solves, 1) << "the closed loop was not certified by an LMI of its own";
    ExpectStableOnTheSegment(p.model, r, 0.0);
    margins.push_back(r.margin);
  }
  EXPECT_NEAR(margins[0], margins[1], 1e-6 * margins[0]);
}

// x1' = x1 at both vertices and no input reaches x1: the vertex
// conditions (necessary for the class) are infeasible, with a certificate.
TEST(PolytopicSynthesisTest, UncontrollableUnstableModeIsProvenInfeasible) {
  const LpvProblem p = TwoVertex(R"({"vertices": [[[1, 0], [0, -1]], [[1, 0], [1, -2]]]})",
                                 R"({"vertices": [[[0], [1]], [[0], [2]]]})");
  for (const auto& solver : Backends()) {
    const SynthesisReport r = SynthesizeModel(p.model, *solver, {});
    EXPECT_EQ(r.verdict, Verdict::kInfeasible) << solver->name() << ": " << r.summary;
    EXPECT_TRUE(r.lmi_verdict.certificate.passed) << r.lmi_verdict.summary;
  }
}

// Bu flips sign between the vertices: at alpha = (1/2, 1/2) there is no
// control and A is unstable, so no scheduled gain can work, although each
// vertex alone is controllable. The vertex conditions cannot prove that:
// the answer must be unknown, never feasible.
TEST(PolytopicSynthesisTest, LostControlAuthorityIsNeverFeasible) {
  const LpvProblem p = TwoVertex(R"({"vertices": [[[0, 1], [1, 0]], [[0, 1], [1, 0]]]})",
                                 R"({"vertices": [[[0], [1]], [[0], [-1]]]})");
  for (const auto& solver : Backends()) {
    for (int polya : {0, 2}) {
      SynthesisOptions o;
      o.polya_order = polya;
      const SynthesisReport r = SynthesizeModel(p.model, *solver, o);
      EXPECT_EQ(r.verdict, Verdict::kUnknown) << solver->name() << ": " << r.summary;
    }
  }
}

TEST(PolytopicSynthesisTest, BadInputsAreRejected) {
  const LpvProblem p = Example();
  auto solver = MakeIpoptSolver();
  SynthesisOptions o;
  o.lyapunov = LyapunovClass::Parse("affine");
  EXPECT_THROW(SynthesizeModel(p.model, *solver, o), InputError);
  o = {};
  o.region.min_damping = 0.5;
  EXPECT_THROW(SynthesizeModel(p.model, *solver, o), InputError);
  o = {};
  o.l2 = true;
  EXPECT_THROW(SynthesizeModel(p.model, *solver, o), InputError);
  o = {};
  o.polya_order = 9;
  EXPECT_THROW(SynthesizeModel(p.model, *solver, o), InputError);
  const LpvProblem no_bu = ParseProblem(
      R"({"format": "lpv-problem/1", "A": {"vertices": [[[-1]], [[-2]]]}})", "no Bu");
  EXPECT_THROW(SynthesizeModel(no_bu.model, *solver, {}), InputError);
  EXPECT_THROW(SynthesizePolytope(LoadProblemFile(testing_support::ProblemPath("gridded_pitch_axis.json")).model,
                                  *solver, {}),
               InputError);
}

// The command prints vertex gains and refuses --table-out for a polytope.
TEST(PolytopicSynthesisTest, CommandPrintsVertexGains) {
  const std::string model = testing_support::ProblemPath("synthesis/polytope_two_vertex_control.json");
  const auto r = testing_support::RunLpv("synthesize " + model + " --polya 1 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["verdict"], "feasible");
  ASSERT_EQ(j["K"].size(), 2u);
  EXPECT_EQ(j["K"][1]["vertex"], 2);
  EXPECT_EQ(j["K"][1]["alpha"][1], 1.0);
  const auto t = testing_support::RunLpv("synthesize " + model + " --table-out " +
                                         testing_support::ScratchPath("polytope_table.json"));
  EXPECT_EQ(t.status, 2);
  EXPECT_NE(t.err.find("vertex gains"), std::string::npos) << t.err;
  EXPECT_EQ(testing_support::RunLpv("synthesize " + model + " --polya 1.5").status, 2);
}

}  // namespace
}  // namespace lpv
