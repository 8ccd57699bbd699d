// The lesson's gain table certified (§4.1, §5.1, §6, §9.1): the frozen
// closed loop at the nodes has the design's poles (zeta = 0.85,
// wn = 2.2 - 0.4 rho, closed form of §4.1), the interpolated loop is frozen
// stable between the nodes, and the whole envelope is certified at the
// schedule filter's rate bound |rho'| <= 0.9 by every Lyapunov class, on
// both LMI backends; `lpv certify lesson --json` reports the same.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include <nlohmann/json.hpp>

#include "lpv/analysis/certify.h"
#include "lpv/analysis/closed_loop.h"
#include "lpv/analysis/table_certification.h"
#include "lpv/analysis/table_loop_certification.h"
#include "lpv/lmi/csdp_solver.h"
#include "lpv/lmi/ipopt_solver.h"
#include "examples/lesson/lesson_axis.h"
#include "examples/lesson/lesson_design.h"
#include "examples/lesson/lesson_lpv.h"
#include "tests/support/cli_runner.h"

namespace lpv::lesson {
namespace {

TEST(LessonCertificationTest, NodesHaveTheDesignedPoles) {
  const std::vector<double> nodes = DefaultLessonNodes();
  const MatrixFunctionPtr closed = LessonClosedLoop(MakeLessonGainTable(nodes));
  for (double rho : nodes) {
    const std::vector<Mode> modes = Modes(closed->Evaluate(Eigen::VectorXd::Constant(1, rho)));
    for (const Mode& m : modes) {
      // Pole placement is exact up to rounding of the gains.
      EXPECT_NEAR(m.damping, kDesignDamping, 1e-12) << rho;
      EXPECT_NEAR(m.natural_frequency, LessonNaturalFrequency(rho), 1e-12) << rho;
    }
  }
  // Between the nodes the cross terms move the poles (§5.1): not the design.
  const std::vector<Mode> mid = Modes(closed->Evaluate(Eigen::VectorXd::Constant(1, 0.25)));
  EXPECT_GT(std::abs(mid[0].damping - kDesignDamping), 1e-4);
}

TEST(LessonCertificationTest, EnvelopeIsCertifiedAtTheRateBoundByEveryClass) {
  const std::vector<double> nodes = DefaultLessonNodes();
  const MatrixFunctionPtr closed = LessonClosedLoop(MakeLessonGainTable(nodes));
  const ParameterSet parameters = LessonParameters(0.9, nodes);
  for (const std::shared_ptr<LmiSolver>& solver :
       {std::shared_ptr<LmiSolver>(MakeIpoptSolver()), std::shared_ptr<LmiSolver>(MakeCsdpSolver())}) {
    for (const char* c : {"constant", "affine", "poly:2"}) {
      CertifyOptions options;
      options.lyapunov = LyapunovClass::Parse(c);
      const CertifyReport r = Certify(*closed, parameters, *solver, options);
      EXPECT_TRUE(r.frozen.stable);
      EXPECT_EQ(r.verdict, Verdict::kFeasible) << solver->name() << " " << c << ": " << r.summary;
      EXPECT_EQ(r.guarantee, CertificateGuarantee::kWholeSetRefinement) << c;
      EXPECT_GT(r.margin, 0.0);
    }
  }
}

TEST(LessonCertificationTest, TableLoopWorkflowIsCertifyAndSearchPerClass) {
  // lpv::CertifyTableLoop (the workflow behind `lpv certify lesson`) gives,
  // per class, what Certify and Search give on the same closed loop, and
  // its report prints one row per class.
  const std::vector<double> nodes = DefaultLessonNodes();
  const GainTable table = MakeLessonGainTable(nodes);
  const ParameterSet parameters = LessonParameters(0.9, nodes);
  auto solver = MakeIpoptSolver();
  TableLoopCertificationOptions options;
  options.classes = {LyapunovClass::Parse("constant"), LyapunovClass::Parse("affine")};
  const TableLoopCertificationReport loop =
      CertifyTableLoop(LessonStateMatrix(), LessonInputMatrix(), table, parameters, *solver, options);
  ASSERT_EQ(loop.classes.size(), 2u);
  for (const TableLoopClassResult& r : loop.classes) {
    CertifyOptions direct;
    direct.lyapunov = r.report.lyapunov;
    const CertifyReport d = Certify(*LessonClosedLoop(table), parameters, *solver, direct);
    EXPECT_EQ(r.report.verdict, Verdict::kFeasible) << r.report.summary;
    // The same problem on the same backend: the same optimum to rounding.
    EXPECT_NEAR(r.report.margin, d.margin, 1e-9 * d.margin) << r.report.lyapunov.ToString();
    EXPECT_TRUE(r.searched);
  }
  EXPECT_TRUE(loop.classes[0].search.rate_independent);    // a constant P has no rate term
  EXPECT_GE(loop.classes[1].search.certified, 0.9);        // certified at the bound, so above it
  EXPECT_EQ(loop.margins.nodes.size(), nodes.size());
  const std::string text = loop.FullReport("at |rho'| <= 0.9");
  EXPECT_NE(text.find("  constant       | feasible"), std::string::npos) << text;
  EXPECT_NE(text.find("  affine         | feasible"), std::string::npos) << text;
  EXPECT_NE(text.find("any rate (a constant P has no rate term)"), std::string::npos) << text;
  options.search_rates = false;
  options.classes = {LyapunovClass::Parse("constant")};
  const TableLoopCertificationReport quick =
      CertifyTableLoop(LessonStateMatrix(), LessonInputMatrix(), table, parameters, *solver, options);
  EXPECT_FALSE(quick.classes.front().searched);
  EXPECT_NE(quick.FullReport("x").find("not searched"), std::string::npos);
}

TEST(LessonCertificationTest, LoopMarginsAtTheNodes) {
  // L(s) = g (k1 + k2 s) / (s^2 + a s + b): relative degree 1, phase above
  // -180 degrees at every frequency, so the gain margin is infinite.
  const std::vector<double> nodes = DefaultLessonNodes();
  const GainTable table = MakeLessonGainTable(nodes);
  const TableMarginReport m = AnalyseTableMargins(*LessonStateMatrix(), *LessonInputMatrix(),
                                                  *GainFunction(table), {nodes}, {"rho"});
  ASSERT_EQ(m.nodes.size(), 3u);
  for (const MarginPoint& p : m.nodes) {
    EXPECT_TRUE(std::isinf(p.margins[0].gain_margin));
    // The phase margin from the transfer function directly, at the
    // reported crossover: 180 + arg L(jw).
    const double rho = p.rho(0);
    const LessonNodeGains g = DesignLessonNode(rho);
    const PlantCoefficients c = LessonPlantCoefficients(rho);
    const double w = p.margins[0].phase_margin_frequency;
    const std::complex<double> s(0.0, w);
    const std::complex<double> L = c.g * (g.k1 + g.k2 * s) / (s * s + c.a * s + c.b);
    EXPECT_NEAR(std::abs(L), 1.0, 1e-9) << rho;
    EXPECT_NEAR(p.margins[0].phase_margin_deg, 180.0 + std::arg(L) * 180.0 / 3.14159265358979323846, 1e-6);
  }
  EXPECT_GT(m.min_phase_margin_deg, 60.0);
}

// `lpv certify lesson --table T` certifies the lesson's plant with a table
// of the user's (it was silently ignored): the lesson's own table written to
// a file gives the same verdict and margin as --nodes; a table of another
// shape, or --nodes with --table, is refused (exit 2); and the deep file of
// the defect report is refused, not a crash.
TEST(LessonCertificationTest, CommandTakesAUserTable) {
  const std::string path = testing_support::ScratchPath("lesson_table.json");
  MakeLessonGainTable({0.0, 0.5, 1.0}).Save(path);
  const auto with_table = testing_support::RunLpv("certify lesson --table " + path + " --no-search --lyapunov constant --json");
  const auto with_nodes = testing_support::RunLpv("certify lesson --nodes 0,0.5,1 --no-search --lyapunov constant --json");
  ASSERT_EQ(with_table.status, 0) << with_table.err;
  ASSERT_EQ(with_nodes.status, 0) << with_nodes.err;
  const nlohmann::json a = nlohmann::json::parse(with_table.out), b = nlohmann::json::parse(with_nodes.out);
  EXPECT_EQ(a["verdict"], b["verdict"]);
  EXPECT_EQ(a["margin"], b["margin"]);
  EXPECT_EQ(testing_support::RunLpv("certify lesson --table " + path + " --nodes 0,1").status, 2);
  EXPECT_EQ(testing_support::RunLpv("certify lesson --table " + testing_support::ProblemPath("gridded_pitch_axis_table.json")).status, 2);
  std::remove(path.c_str());
  const std::string deep = testing_support::ScratchPath("deep.json");
  std::ofstream(deep) << std::string(100000, '[') << std::string(100000, ']');
  for (const char* command : {"validate ", "certify ", "certify lesson --table "}) {
    const auto r = testing_support::RunLpv(std::string(command) + deep);
    EXPECT_EQ(r.status, 2) << command << r.err;
    EXPECT_NE(r.err.find("nested deeper than 64"), std::string::npos) << command << r.err;
  }
  std::remove(deep.c_str());
}

TEST(LessonCertificationTest, CommandReportsEachClass) {
  const auto r = testing_support::RunLpv("certify lesson --json --no-search");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["verdict"], "feasible");
  EXPECT_EQ(j["frozen"], "stable");
  EXPECT_GT(j["margin"].get<double>(), 0.0);
  ASSERT_EQ(j["classes"].size(), 3u);
  EXPECT_EQ(j["classes"][2]["lyapunov"], "poly:2");
  ASSERT_EQ(j["node_modes"].size(), 3u);
  EXPECT_NEAR(j["node_modes"][1]["natural_frequency"].get<double>(), 2.0, 1e-12);
  const auto s = testing_support::RunLpv("certify lesson --lyapunov affine --rate 0.5 --json");
  ASSERT_EQ(s.status, 0) << s.err;
  const nlohmann::json k = nlohmann::json::parse(s.out);
  ASSERT_EQ(k["classes"].size(), 1u);
  EXPECT_EQ(k["rate"], 0.5);
  EXPECT_TRUE(k["classes"][0].contains("bracket"));
  EXPECT_EQ(testing_support::RunLpv("certify lesson --nodes 0,2").status, 2);
  EXPECT_EQ(testing_support::RunLpv("certify lesson --rate -1").status, 2);
  EXPECT_EQ(testing_support::RunLpv("certify " + std::string(LPV_SOURCE_DIR) + "/problems/spring.json --rate 1").status, 2);
}

}  // namespace
}  // namespace lpv::lesson
