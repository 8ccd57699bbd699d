// Tests of lpv/synthesis: LPV state-feedback synthesis by LMIs, verified
// independently of the synthesis (frozen closed-loop eigenvalues and the
// Lyapunov inequality with P = Y^-1 on a dense grid, and Certify on the loop
// as the runtime interpolates the table), on both LMI backends; an
// uncontrollable unstable mode is proven infeasible; the effort bound holds;
// the L2 design's bounds against frozen H-infinity norms computed
// independently (tests/support/hinf_reference.h).
#include "lpv/synthesis/synthesis.h"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdlib>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "lpv/core/error.h"
#include "lpv/lmi/csdp_solver.h"
#include "lpv/lmi/ipopt_solver.h"
#include "lpv/model/problem_file.h"
#include "tests/support/cli_runner.h"
#include "tests/support/hinf_reference.h"

namespace lpv {
namespace {

std::vector<std::shared_ptr<LmiSolver>> Backends() {
  return {std::shared_ptr<LmiSolver>(MakeIpoptSolver()), std::shared_ptr<LmiSolver>(MakeCsdpSolver())};
}

// x1' = x2, x2' = (1 + rho) x1 + u: unstable for every rho in [0, 1].
LpvProblem Unstable(double rate) {
  return ParseProblem(R"({"format": "lpv-problem/1", "name": "unstable",
    "parameters": [{"name": "rho", "min": 0, "max": 1, "rate": )" + std::to_string(rate) + R"(}],
    "A": {"affine": {"1": [[0, 1], [1, 0]], "rho": [[0, 0], [1, 0]]}},
    "Bu": [[0], [1]]})", "unstable");
}

TEST(SynthesisTest, StabilisesAnUnstablePlantAndTheTableIsCertified) {
  for (const auto& solver : Backends()) {
    for (const char* lyapunov : {"constant", "affine"}) {
      SynthesisOptions o;
      o.lyapunov = LyapunovClass::Parse(lyapunov);
      o.decay_rate = 0.5;
      const LpvProblem p = Unstable(0.5);
      const SynthesisReport r = SynthesizeModel(p.model, *solver, o);
      ASSERT_EQ(r.verdict, Verdict::kFeasible) << solver->name() << " " << lyapunov << ": " << r.summary;
      EXPECT_TRUE(r.effort_bound_met);
      EXPECT_TRUE(r.dense.passed) << r.summary;
      // Independently: the frozen closed loop at every node decays at least
      // at the requested rate, and ||K|| respects the effort bound.
      for (std::size_t k = 0; k < r.nodes.size(); ++k) {
        const double rho = r.nodes[k](0);
        Eigen::Matrix2d Acl;
        Acl << 0, 1, 1 + rho, 0;
        Acl.row(1) -= r.K[k].row(0);
        const double abscissa = Eigen::EigenSolver<Eigen::Matrix2d>(Acl).eigenvalues().real().maxCoeff();
        EXPECT_LT(abscissa, -o.decay_rate + 1e-9) << rho;
        EXPECT_LE(Eigen::JacobiSVD<Eigen::MatrixXd>(r.K[k]).singularValues()(0), o.effort_bound * (1 + 1e-6));
      }
      // The certification of the tabulated loop proves the decay rate over
      // the whole set at |rho'| <= 0.5.
      EXPECT_EQ(r.closed_loop.guarantee, CertificateGuarantee::kWholeSetRefinement);
      EXPECT_GE(r.closed_loop.certified_decay_rate, o.decay_rate);
    }
  }
}

TEST(SynthesisTest, BackendsAgreeOnTheMargin) {
  const LpvProblem p = LoadProblemFile(testing_support::ProblemPath("gridded_pitch_axis.json"));
  std::vector<double> margins;
  for (const auto& solver : Backends()) {
    const SynthesisReport r = SynthesizeModel(p.model, *solver, {});
    ASSERT_EQ(r.verdict, Verdict::kFeasible) << solver->name() << ": " << r.summary;
    margins.push_back(r.margin);
  }
  // The margin LMI's optimum; both solvers to 1e-8 relative tolerance,
  // measured 5e-7 apart, held to 1e-5.
  EXPECT_NEAR(margins[0], margins[1], 1e-5 * margins[1]);
}

TEST(SynthesisTest, UncontrollableUnstableModeIsProvenInfeasible) {
  // x1' = x1 (unstable, untouched by u), x2' = -x2 + u.
  const LpvProblem p = ParseProblem(R"({"format": "lpv-problem/1", "name": "uncontrollable",
    "parameters": [{"name": "rho", "min": 0, "max": 1, "rate": "unbounded"}],
    "A": {"affine": {"1": [[1, 0], [0, -1]], "rho": [[0, 0], [0, 0.5]]}},
    "Bu": [[0], [1]]})", "uncontrollable");
  for (const auto& solver : Backends()) {
    const SynthesisReport r = SynthesizeModel(p.model, *solver, {});
    EXPECT_EQ(r.verdict, Verdict::kInfeasible) << solver->name() << ": " << r.summary;
    EXPECT_TRUE(r.lmi_verdict.certificate.passed) << r.lmi_verdict.summary;
    EXPECT_FALSE(r.table);
  }
}

TEST(SynthesisTest, BadInputsAreRejected) {
  std::unique_ptr<LmiSolver> solver = MakeIpoptSolver();
  const LpvProblem spring = LoadProblemFile(testing_support::ProblemPath("spring.json"));  // no Bu
  EXPECT_THROW(SynthesizeModel(spring.model, *solver, {}), InputError);
  SynthesisOptions bad;
  bad.effort_bound = 0.0;
  EXPECT_THROW(SynthesizeModel(Unstable(0.5).model, *solver, bad), InputError);
  bad = {};
  bad.decay_rate = -1;
  EXPECT_THROW(SynthesizeModel(Unstable(0.5).model, *solver, bad), InputError);
}

TEST(SynthesisTest, CommandWritesATableThatCertifies) {
  const std::string table = testing_support::ScratchPath("synthesised_table.json");
  const std::string model = testing_support::ProblemPath("gridded_pitch_axis.json");
  const auto r = testing_support::RunLpv("synthesize " + model + " --lyapunov affine --table-out " + table + " --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["verdict"], "feasible");
  EXPECT_GT(j["margin"].get<double>(), 0.0);
  EXPECT_EQ(j["K"].size(), 15u);
  EXPECT_TRUE(j["dense_check"]["passed"].get<bool>());
  // The gain as a function: W(rho) Y(rho)^-1 from the printed coefficients
  // equals the printed K at every node (affine basis: phi = (1, theta_1,
  // theta_2), theta = (rho - offset) / scale). 1e-9 relative: the JSON
  // numbers are printed to full precision.
  const nlohmann::json& Yj = j["gain_function"]["Y"];
  const nlohmann::json& Wj = j["gain_function"]["W"];
  auto matrix = [](const nlohmann::json& m) {
    Eigen::MatrixXd M(m.size(), m[0].size());
    for (std::size_t row = 0; row < m.size(); ++row) {
      for (std::size_t col = 0; col < m[0].size(); ++col) M(row, col) = m[row][col].get<double>();
    }
    return M;
  };
  for (const nlohmann::json& node : j["K"]) {
    Eigen::MatrixXd Y = Eigen::MatrixXd::Zero(matrix(Yj["P"][0]).rows(), matrix(Yj["P"][0]).cols());
    Eigen::MatrixXd W = Eigen::MatrixXd::Zero(matrix(Wj["P"][0]).rows(), matrix(Wj["P"][0]).cols());
    for (std::size_t k = 0; k < Yj["basis"].size(); ++k) {
      double phi = 1.0;
      for (std::size_t d = 0; d < Yj["basis"][k].size(); ++d) {
        const double theta = (node["rho"][d].get<double>() - Yj["offset"][d].get<double>()) / Yj["scale"][d].get<double>();
        phi *= std::pow(theta, Yj["basis"][k][d].get<int>());
      }
      Y += phi * matrix(Yj["P"][k]);
      W += phi * matrix(Wj["P"][k]);
    }
    const Eigen::MatrixXd K = W * Y.inverse(), printed = matrix(node["K"]);
    EXPECT_LE((K - printed).norm(), 1e-9 * printed.norm()) << node["rho"];
  }
  // The table, reloaded, certifies through `lpv certify --table` as well.
  const auto c = testing_support::RunLpv("certify " + model + " --table " + table + " --lyapunov affine --json");
  ASSERT_EQ(c.status, 0) << c.err;
  EXPECT_EQ(nlohmann::json::parse(c.out)["verdict"], "feasible");
  EXPECT_EQ(testing_support::RunLpv("synthesize " + testing_support::ProblemPath("spring.json")).status, 2);
  EXPECT_EQ(testing_support::RunLpv("synthesize " + model + " --effort 0").status, 2);
}

// --evidence packages the tabulated loop's certificate with the model and
// the table; lpv verify re-checks it without solving, and a tampered table
// is caught by its checksum.
TEST(SynthesisTest, EvidencePackageOfTheSynthesisedTableVerifies) {
  const std::string dir = testing_support::ScratchPath("synthesis_evidence");
  ASSERT_EQ(std::system(("rm -rf " + dir + " " + dir + "2 " + dir + "3").c_str()), 0);
  const std::string model = testing_support::ProblemPath("gridded_pitch_axis.json");
  const auto r = testing_support::RunLpv("synthesize " + model + " --lyapunov affine --evidence " + dir + " --json");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["verdict"], "feasible");
  const auto v = testing_support::RunLpv("verify " + dir + " --json");
  ASSERT_EQ(v.status, 0) << v.err;
  const nlohmann::json j = nlohmann::json::parse(v.out);
  EXPECT_TRUE(j["verified"].get<bool>()) << v.out;
  EXPECT_EQ(j["subject"], "file+table");
  EXPECT_EQ(j["recorded_verdict"], "feasible");
  ASSERT_EQ(std::system(("sed -i '0,/40.0,/s//41.0,/' " + dir + "/table.json").c_str()), 0);
  // A tampered table does not check out: exit 3, as for a failing
  // certificate.
  const auto tampered = testing_support::RunLpv("verify " + dir);
  EXPECT_EQ(tampered.status, 3);
  EXPECT_NE(tampered.out.find("checksum mismatch"), std::string::npos) << tampered.out;
  EXPECT_EQ(testing_support::RunLpv("synthesize lesson --evidence " + dir + "2").status, 2);
  EXPECT_EQ(testing_support::RunLpv("synthesize " + testing_support::ProblemPath("synthesis/polytope_two_vertex_control.json") +
                                    " --evidence " + dir + "3")
                .status,
            2);
  EXPECT_EQ(std::system(("rm -rf " + dir + " " + dir + "2 " + dir + "3").c_str()), 0);
}

// problems/synthesis/scheduled_oscillator_l2.json: rate-bounded (|rho'| <=
// 0.5) L2 design with constant and affine Y, W on both backends. Checked
// independently of the design:
//  - no scheduled gain can do better at a node than the frozen optimum
//    there (DGKF Riccati bisection), so gamma_lmi >= max_k gamma*(rho_k);
//  - the tabulated loop's certified gain is at least every frozen loop's
//    H-infinity norm at the nodes (frozen parameters are admissible
//    trajectories), and with a constant Y at most the design bound times
//    the analysis' slack;
//  - the two backends agree on gamma_lmi to 1e-6 relative (measured: 3e-9
//    constant, 4e-10 affine).
TEST(SynthesisTest, L2DesignIsBoundedByFrozenOptimaAndCertified) {
  const LpvProblem p = LoadProblemFile(testing_support::ProblemPath("synthesis/scheduled_oscillator_l2.json"));
  const Eigen::MatrixXd B = p.model.b().Evaluate(Eigen::VectorXd::Zero(1)), Bu = p.model.bu().Evaluate(Eigen::VectorXd::Zero(1));
  const Eigen::MatrixXd C = p.model.c().Evaluate(Eigen::VectorXd::Zero(1)), Du = p.model.du().Evaluate(Eigen::VectorXd::Zero(1));
  for (const char* lyapunov : {"constant", "affine"}) {
    std::vector<double> gammas;
    for (const auto& solver : Backends()) {
      SynthesisOptions o;
      o.lyapunov = LyapunovClass::Parse(lyapunov);
      o.l2 = true;
      const SynthesisReport r = SynthesizeModel(p.model, *solver, o);
      ASSERT_EQ(r.verdict, Verdict::kFeasible) << solver->name() << " " << lyapunov << ": " << r.summary;
      ASSERT_TRUE(r.l2.requested);
      EXPECT_GT(r.l2.dense_margin, 0.0) << r.summary;
      EXPECT_TRUE(r.dense.passed);
      ASSERT_EQ(r.l2.certified.verdict, Verdict::kFeasible) << r.l2.certified.summary;
      double frozen_optimum = 0.0, frozen_norm = 0.0;
      for (std::size_t k = 0; k < r.nodes.size(); ++k) {
        const Eigen::MatrixXd A = p.model.a().Evaluate(r.nodes[k]);
        // z = [C1 x; u] with C1 the first two rows of C.
        frozen_optimum = std::max(frozen_optimum, testing::StateFeedbackHinfOptimum(A, B, Bu, C.topRows(2)));
        frozen_norm = std::max(frozen_norm, testing::HinfNorm(A - Bu * r.K[k], B, C - Du * r.K[k]));
      }
      EXPECT_GE(r.l2.gamma_lmi, frozen_optimum * (1.0 - 1e-6)) << solver->name() << " " << lyapunov;
      EXPECT_GE(r.l2.certified.gamma, frozen_norm * (1.0 - 1e-9)) << solver->name() << " " << lyapunov;
      EXPECT_LE(frozen_norm, r.l2.gamma_design) << solver->name() << " " << lyapunov;
      if (std::string(lyapunov) == "constant") {
        // K is then the same everywhere and P = Y^-1 is a constant P the
        // analysis may use at gamma_c: its optimum is at most gamma_c, its
        // certified bound that times (1 + its slack 1e-2).
        EXPECT_LE(r.l2.certified.gamma, r.l2.gamma_design * 1.01 + 1e-9) << solver->name();
      }
      gammas.push_back(r.l2.gamma_lmi);
    }
    EXPECT_NEAR(gammas[0], gammas[1], 1e-6 * gammas[0]) << lyapunov;
  }
}

// The command: --l2 reports the L2 keys; a file without the channel, a
// pole region with --l2, and --l2 on the built-in lesson are rejected.
TEST(SynthesisTest, CommandDesignsForTheL2Gain) {
  const std::string model = testing_support::ProblemPath("synthesis/scheduled_oscillator_l2.json");
  const auto r = testing_support::RunLpv("synthesize " + model + " --l2 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["verdict"], "feasible");
  EXPECT_EQ(j["l2"]["verdict"], "feasible");
  EXPECT_GT(j["l2"]["gamma"].get<double>(), j["l2"]["gamma_lmi"].get<double>());
  EXPECT_GT(j["l2"]["dense_margin"].get<double>(), 0.0);
  EXPECT_EQ(j["K"].size(), 3u);  // the file's grid
  EXPECT_TRUE(j["warnings"].empty()) << j["warnings"];
  // Issue 24 item 9: without Du the control is not penalised, the L2
  // infimum is cheap control (||K|| grows without bound), and the command
  // says so on stderr and in "warnings" rather than returning a large K
  // silently (the repro missile gave ||K|| = 2602).
  nlohmann::json cheap = nlohmann::json::parse(testing_support::ReadTextFile(model));
  cheap.erase("Du");
  cheap["C"] = {{1, 0}, {0, 0.3}};
  cheap["outputs"] = {{{"name", "position"}}, {{"name", "scaled velocity"}}};
  const std::string cheap_path = testing_support::ScratchPath("cheap_control.json");
  testing_support::WriteTextFile(cheap_path, cheap.dump());
  const auto c = testing_support::RunLpv("synthesize " + cheap_path + " --l2 --json");
  ASSERT_EQ(c.status, 0) << c.err;
  const nlohmann::json cj = nlohmann::json::parse(c.out);
  ASSERT_EQ(cj["warnings"].size(), 1u) << c.out;
  EXPECT_NE(cj["warnings"][0].get<std::string>().find("not penalised"), std::string::npos) << cj["warnings"];
  EXPECT_NE(c.err.find("warning: " + cheap_path), std::string::npos) << c.err;
  // A Du that penalises one input of two is flagged too; both, not.
  nlohmann::json two = nlohmann::json::parse(testing_support::ReadTextFile(model));
  two["Bu"] = {{0.5, 0}, {1, 1}};
  two["inputs"] = {{{"name", "u1"}}, {{"name", "u2"}}};
  two["Du"] = {{0, 0}, {0, 0}, {1, 0}};
  testing_support::WriteTextFile(cheap_path, two.dump());
  const auto half = testing_support::RunLpv("synthesize " + cheap_path + " --l2 --json");
  ASSERT_EQ(half.status, 0) << half.err;
  EXPECT_EQ(nlohmann::json::parse(half.out)["warnings"].size(), 1u) << half.out;
  two["C"] = {{1, 0}, {0, 0.3}, {0, 0}, {0, 0}};
  two["Du"] = {{0, 0}, {0, 0}, {1, 0}, {0, 1}};
  two["outputs"] = {{{"name", "position"}}, {{"name", "scaled velocity"}}, {{"name", "u1"}}, {{"name", "u2"}}};
  testing_support::WriteTextFile(cheap_path, two.dump());
  const auto full = testing_support::RunLpv("synthesize " + cheap_path + " --l2 --json");
  ASSERT_EQ(full.status, 0) << full.err;
  EXPECT_TRUE(nlohmann::json::parse(full.out)["warnings"].empty()) << full.out;
  std::remove(cheap_path.c_str());
  const auto no_channel = testing_support::RunLpv("synthesize " + testing_support::ProblemPath("gridded_pitch_axis.json") + " --l2");
  EXPECT_EQ(no_channel.status, 2);
  EXPECT_NE(no_channel.err.find("B and C"), std::string::npos) << no_channel.err;
  EXPECT_EQ(testing_support::RunLpv("synthesize " + model + " --l2 --damping 0.5").status, 2);
  EXPECT_EQ(testing_support::RunLpv("synthesize lesson --l2").status, 2);
  // Not implemented, so refused rather than ignored: an L2 evidence
  // package, and a Polya order for a box model or the lesson.
  EXPECT_EQ(testing_support::RunLpv("synthesize " + model + " --l2 --evidence " +
                                    testing_support::ScratchPath("l2_evidence")).status,
            2);
  EXPECT_EQ(testing_support::RunLpv("synthesize " + model + " --polya 1").status, 2);
  EXPECT_EQ(testing_support::RunLpv("synthesize lesson --polya 1").status, 2);
}

// Issue 24 item 9: the human report printed only K's first row at each
// node. Now every row, one line per node and input, under a header naming
// the node's coordinates, the input and the states, the columns aligned
// (each value ends where its header ends) and the values --json's to the 6
// significant digits printed.
TEST(SynthesisTest, CommandPrintsEveryRowOfKAligned) {
  const std::string model = testing_support::ProblemPath("interpolation/two_input_oscillator.json");
  const auto human = testing_support::RunLpv("synthesize " + model);
  ASSERT_EQ(human.status, 0) << human.err;
  const auto js = testing_support::RunLpv("synthesize " + model + " --json");
  ASSERT_EQ(js.status, 0) << js.err;
  const nlohmann::json K = nlohmann::json::parse(js.out)["K"];
  ASSERT_EQ(K.size(), 2u);
  std::istringstream in(human.out.substr(human.out.find("K (u = -K x) at the nodes:\n") + 27));
  std::string header;
  std::getline(in, header);
  const std::vector<std::string> names = {"at rho", "input", "x1", "x2"};
  std::vector<std::size_t> ends;
  for (const std::string& name : names) {
    const std::size_t at = header.find(name, ends.empty() ? 0 : ends.back());
    ASSERT_NE(at, std::string::npos) << header;
    ends.push_back(at + name.size());
  }
  for (std::size_t node = 0; node < 2; ++node) {
    for (std::size_t input = 0; input < 2; ++input) {
      std::string line;
      ASSERT_TRUE(static_cast<bool>(std::getline(in, line))) << human.out;
      std::istringstream cells(line);
      double rho = 0.0, k1 = 0.0, k2 = 0.0;
      std::string name;
      cells >> rho >> name >> k1 >> k2;
      ASSERT_FALSE(cells.fail()) << line;
      EXPECT_EQ(rho, K[node]["rho"][0].get<double>()) << line;
      EXPECT_EQ(name, "u" + std::to_string(input + 1)) << line;
      const double e1 = K[node]["K"][input][0].get<double>(), e2 = K[node]["K"][input][1].get<double>();
      EXPECT_NEAR(k1, e1, 1e-5 * std::abs(e1)) << line;
      EXPECT_NEAR(k2, e2, 1e-5 * std::abs(e2)) << line;
      // Right-aligned numbers end under their headers' ends.
      for (std::size_t c : {0u, 2u, 3u}) {
        ASSERT_GE(line.size(), ends[c]) << line;
        EXPECT_NE(line[ends[c] - 1], ' ') << names[c] << ": " << line;
        EXPECT_TRUE(line.size() == ends[c] || line[ends[c]] == ' ') << names[c] << ": " << line;
      }
    }
  }
}

TEST(SynthesisTest, PoleRegionHoldsAtTheNodesByEigenvalues) {
  for (const auto& solver : Backends()) {
    SynthesisOptions o;
    o.lyapunov = LyapunovClass::Parse("affine");
    o.region.min_damping = 0.95;  // both bind: see WithoutTheRegionTheDesignLeavesIt
    o.region.max_frequency = 1.3;
    const SynthesisReport r = SynthesizeModel(Unstable(0.5).model, *solver, o);
    ASSERT_TRUE(r.table) << solver->name() << ": " << r.summary;
    ASSERT_TRUE(r.region.checked);
    EXPECT_TRUE(r.region.passed) << r.summary;
    // Independently: each node's closed-loop eigenvalues (2 x 2, written
    // out) in the sector and the disk.
    for (std::size_t k = 0; k < r.nodes.size(); ++k) {
      const double rho = r.nodes[k](0);
      Eigen::Matrix2d Acl;
      Acl << 0, 1, 1 + rho, 0;
      Acl.row(1) -= r.K[k].row(0);
      // (A named vector: eigenvalues() refers into the solver, which a
      // temporary would take with it before the loop runs.)
      const Eigen::Vector2cd eigenvalues = Eigen::EigenSolver<Eigen::Matrix2d>(Acl).eigenvalues();
      for (const std::complex<double>& z : eigenvalues) {
        EXPECT_LE(std::abs(z), 1.3 * (1 + 1e-9)) << rho;
        EXPECT_GE(-z.real() / std::abs(z), 0.95 - 1e-9) << rho;
      }
    }
  }
}

// The region test above is not vacuous: the same design without a region
// leaves both the sector (damping 0.95) and the disk (|lambda| <= 1.3) at
// some node, by eigenvalues (measured: damping 0.918 / 0.908, |lambda|
// 1.461 / 1.450 on Ipopt / CSDP).
TEST(SynthesisTest, WithoutTheRegionTheDesignLeavesIt) {
  for (const auto& solver : Backends()) {
    SynthesisOptions o;
    o.lyapunov = LyapunovClass::Parse("affine");
    const SynthesisReport r = SynthesizeModel(Unstable(0.5).model, *solver, o);
    ASSERT_EQ(r.verdict, Verdict::kFeasible) << r.summary;
    double worst_damping = 1.0, largest = 0.0;
    for (std::size_t k = 0; k < r.nodes.size(); ++k) {
      Eigen::Matrix2d Acl;
      Acl << 0, 1, 1 + r.nodes[k](0), 0;
      Acl.row(1) -= r.K[k].row(0);
      const Eigen::Vector2cd eigenvalues = Eigen::EigenSolver<Eigen::Matrix2d>(Acl).eigenvalues();
      for (const std::complex<double>& z : eigenvalues) {
        worst_damping = std::min(worst_damping, -z.real() / std::abs(z));
        largest = std::max(largest, std::abs(z));
      }
    }
    EXPECT_LT(worst_damping, 0.95) << solver->name();
    EXPECT_GT(largest, 1.3) << solver->name();
    // The dense check reports the same quantities over the refined grid.
    EXPECT_LE(r.dense.worst_damping, worst_damping + 1e-12);
    EXPECT_GE(r.dense.largest_frequency, largest - 1e-12);
  }
}

// An uncontrollable mode with damping 0.05 (x1, x2) beside a controllable
// unstable one (x3): no gain puts every pole in the sector of damping 0.5.
TEST(SynthesisTest, UnreachableSectorIsProvenInfeasible) {
  const LpvProblem p = ParseProblem(R"({"format": "lpv-problem/1", "name": "sector",
    "parameters": [{"name": "rho", "min": 0, "max": 1, "rate": 0}],
    "A": [[-0.1, 2, 0], [-2, -0.1, 0], [0, 0, 1]], "Bu": [[0], [0], [1]]})", "sector");
  for (const auto& solver : Backends()) {
    SynthesisOptions o;
    o.region.min_damping = 0.5;
    const SynthesisReport r = SynthesizeModel(p.model, *solver, o);
    EXPECT_EQ(r.verdict, Verdict::kInfeasible) << solver->name() << ": " << r.summary;
    EXPECT_TRUE(r.lmi_verdict.certificate.passed) << r.lmi_verdict.summary;
    // Without the sector the same plant is stabilised.
    EXPECT_EQ(SynthesizeModel(p.model, *solver, {}).verdict, Verdict::kFeasible) << solver->name();
  }
}

TEST(SynthesisTest, ImpossiblePoleRegionIsProvenInfeasible) {
  // Decay 2 /s puts every pole left of -2; |lambda| <= 1 excludes them all.
  for (const auto& solver : Backends()) {
    SynthesisOptions o;
    o.decay_rate = 2.0;
    o.region.max_frequency = 1.0;
    const SynthesisReport r = SynthesizeModel(Unstable(0.5).model, *solver, o);
    EXPECT_EQ(r.verdict, Verdict::kInfeasible) << solver->name() << ": " << r.summary;
    EXPECT_FALSE(r.table);
  }
  const auto solver = MakeIpoptSolver();
  SynthesisOptions bad;
  bad.region.min_damping = 1.0;
  EXPECT_THROW(SynthesizeModel(Unstable(0.5).model, *solver, bad), InputError);
  bad = {};
  bad.region.max_frequency = 0.0;
  EXPECT_THROW(SynthesizeModel(Unstable(0.5).model, *solver, bad), InputError);
}

TEST(SynthesisTest, TrackingFeedforwardGivesUnitDcGainAtEveryNode) {
  SynthesisOptions o;
  o.lyapunov = LyapunovClass::Parse("affine");
  o.tracked_output = Eigen::MatrixXd(1, 2);
  o.tracked_output << 1, 0;
  o.references = SignalList::Anonymous(1, "r");
  const auto solver = MakeIpoptSolver();
  const LpvProblem p = Unstable(0.5);
  const SynthesisReport r = SynthesizeModel(p.model, *solver, o);
  ASSERT_TRUE(r.table) << r.summary;
  ASSERT_EQ(r.table->n_references(), 1u);
  for (std::size_t k = 0; k < r.nodes.size(); ++k) {
    // Independently: x' = (A - Bu K) x + Bu Kr r settles at x1 = r.
    const double rho = r.nodes[k](0);
    Eigen::Matrix2d Acl;
    Acl << 0, 1, 1 + rho, 0;
    Acl.row(1) -= r.K[k].row(0);
    const Eigen::Vector2d b(0, 1);
    const Eigen::Vector2d x = -Acl.inverse() * b * r.table->node(k).Kr(0, 0);
    EXPECT_NEAR(x(0), 1.0, 1e-12) << rho;
  }
  SynthesisOptions bad = o;
  bad.tracked_output = Eigen::MatrixXd::Ones(2, 2);
  EXPECT_THROW(SynthesizeModel(p.model, *solver, bad), InputError);
  bad = o;
  bad.tracked_output << 0, 1;  // the rate: zero DC gain, no Kr exists
  EXPECT_THROW(SynthesizeModel(p.model, *solver, bad), InputError);
  // Nearly so: a DC gain of 1e-12 |C| |x| would need Kr ~ 1e12; refused as
  // singular (the threshold is 1e-9 relative to |C_i| |x_j|), not inverted.
  bad = o;
  bad.tracked_output << 1e-12, 1;
  EXPECT_THROW(SynthesizeModel(p.model, *solver, bad), InputError);
  // An output in other units is no reason to refuse: C = [1e-12, 0] gives
  // Kr 1e12 times the one above (the same K: the LMI does not see C).
  SynthesisOptions small = o;
  small.tracked_output << 1e-12, 0;
  const SynthesisReport rs = SynthesizeModel(p.model, *solver, small);
  ASSERT_TRUE(rs.table) << rs.summary;
  for (std::size_t k = 0; k < r.nodes.size(); ++k) {
    EXPECT_NEAR(rs.table->node(k).Kr(0, 0) * 1e-12, r.table->node(k).Kr(0, 0),
                1e-9 * std::abs(r.table->node(k).Kr(0, 0)));
  }
}

// Issue 6 item 3 end to end: the lesson's plant synthesised at |rho'| <=
// 0.9 with a decay rate of 1.5 /s, certified as the runtime interpolates it,
// simulated with CVODE beside the lesson's own table.
TEST(SynthesisTest, LessonEndToEnd) {
  const std::string table = testing_support::ScratchPath("lesson_synthesised.json");
  const auto r = testing_support::RunLpv("synthesize lesson --lyapunov affine --decay 1.5 --table-out " + table + " --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  const nlohmann::json& s = j["synthesized"];
  EXPECT_EQ(s["verdict"], "feasible");
  EXPECT_GE(s["certified_decay_rate"].get<double>(), 1.5);
  EXPECT_EQ(s["status"], "completed");
  EXPECT_TRUE(j["dense_check"]["passed"].get<bool>());
  // The lesson's table has no affine certificate of decay 1.5 /s (its
  // largest certified decay with an affine P is about 1.03 /s), and its
  // CVODE run is the one docs/guide.md and lesson_scenario_test reproduce
  // (0.069618195426; 1e-9: the same program, deterministic).
  EXPECT_NE(j["lesson"]["verdict"], "feasible");
  EXPECT_NEAR(j["lesson"]["rms_error"].get<double>(), 0.069618195426, 1e-9);
  // The synthesised loop tracks (within 20 % of the lesson's RMS error)
  // without saturating.
  EXPECT_LT(s["rms_error"].get<double>(), 1.2 * 0.069618195426);
  EXPECT_EQ(s["saturation_time"].get<double>(), 0.0);
  // The saved table through `lpv simulate lesson --table`: the same run.
  const auto sim = testing_support::RunLpv("simulate lesson --table " + table + " --integrator cvode --json");
  ASSERT_EQ(sim.status, 0) << sim.err;
  EXPECT_NEAR(nlohmann::json::parse(sim.out)["rms_error"].get<double>(), s["rms_error"].get<double>(), 1e-12);
  EXPECT_EQ(testing_support::RunLpv("simulate lesson --table " + table + " --nodes 0,1").status, 2);
  std::remove(table.c_str());
  EXPECT_EQ(testing_support::RunLpv("synthesize lesson --nodes 0,2").status, 2);
  // Coordinated node designs (lesson §4): damping >= 0.8, |lambda| <= 3.
  const auto region = testing_support::RunLpv("synthesize lesson --lyapunov affine --damping 0.8 --max-frequency 3 --json");
  ASSERT_EQ(region.status, 0) << region.err;
  const nlohmann::json g = nlohmann::json::parse(region.out);
  EXPECT_EQ(g["verdict"], "feasible");
  EXPECT_TRUE(g["region"]["passed"].get<bool>());
  EXPECT_GE(g["region"]["node_worst_damping"].get<double>(), 0.8 - 1e-9);
  EXPECT_EQ(testing_support::RunLpv("synthesize lesson --damping 1").status, 2);
  EXPECT_EQ(testing_support::RunLpv("synthesize " + testing_support::ProblemPath("gridded_pitch_axis.json") + " --rate 1").status, 2);
}

}  // namespace
}  // namespace lpv
