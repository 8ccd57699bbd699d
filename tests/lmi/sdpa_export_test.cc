// Tests of lpv/lmi/sdpa_export: the exact SDPA sparse text of a small problem
// written by hand, the input checks, and a cross-check of exported
// common-Lyapunov problems with the Debian binaries csdp and sdpa against
// optima known in closed form or bracketed independently.
#include "lpv/lmi/sdpa_export.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <Eigen/Core>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <optional>
#include <sstream>
#include <string>

#include "tests/support/number_after.h"
#include "tests/support/input_error_of.h"

namespace lpv {
namespace {

using ::lpv::testing_support::InputErrorOf;
using ::testing::HasSubstr;

Eigen::MatrixXd Mat2(double a, double b, double c, double d) {
  Eigen::MatrixXd M(2, 2);
  M << a, b, c, d;
  return M;
}

TEST(SdpaExportTest, TinyProblemHasTheHandWrittenText) {
  LmiProblem problem;
  const VariableId t = problem.AddScalar("t");        // x1
  const VariableId p = problem.AddSymmetric("P", 2);  // x2 = P00, x3 = P01, x4 = P11
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(2, 2);
  // Block 1: P - t I >= 0.25 I.
  problem.AddLmi("p", problem.Var(p) - problem.Scaled(t, I), 0.25);
  // Block 2: 3 - 2 t >= 0.
  problem.AddLmi("t", LmiExpression::Constant(Eigen::MatrixXd::Constant(1, 1, 3.0)) -
                          problem.Scaled(t, Eigen::MatrixXd::Constant(1, 1, 2.0)));
  // Block 3 (LP, 2 entries): P00 - P11 - 0.5 = 0.
  problem.AddEquality("diff", I.row(0) * problem.Var(p) * I.col(0) -
                                  I.row(1) * problem.Var(p) * I.col(1) -
                                  LmiExpression::Constant(Eigen::MatrixXd::Constant(1, 1, 0.5)));
  Eigen::VectorXd c = Eigen::VectorXd::Zero(4);
  c[0] = -1.0;
  problem.SetObjective(c, 1.5);
  std::ostringstream out;
  WriteSdpaSparse(problem, out);
  // F0 = -(constant - margin I) per LMI block; the equality row a'x + b with
  // a = (0, 1, 0, -1), b = -0.5 gives F0 = (-b, b) = (0.5, -0.5) and
  // F_k = (a_k, -a_k) on the diagonal block.
  EXPECT_EQ(out.str(),
            "\"lpv LMI problem: scalars 4, LMI blocks 2, equality rows 1\n"
            "\"objective constant (not in the SDPA data): 1.5\n"
            "4\n"
            "3\n"
            "2 1 -2\n"
            "-1 0 0 0\n"
            "0 1 1 1 0.25\n"
            "0 1 2 2 0.25\n"
            "0 2 1 1 -3\n"
            "0 3 1 1 0.5\n"
            "0 3 2 2 -0.5\n"
            "1 1 1 1 -1\n"
            "1 1 2 2 -1\n"
            "1 2 1 1 -2\n"
            "2 1 1 1 1\n"
            "2 3 1 1 1\n"
            "2 3 2 2 -1\n"
            "3 1 1 2 1\n"
            "4 1 2 2 1\n"
            "4 3 1 1 -1\n"
            "4 3 2 2 1\n");
}

TEST(SdpaExportTest, ProblemsWithoutVariablesOrConstraintsAreRejected) {
  LmiProblem empty;
  std::ostringstream out;
  EXPECT_THAT(InputErrorOf([&] { WriteSdpaSparse(empty, out); }),
              HasSubstr("no decision variables"));
  LmiProblem unconstrained;
  unconstrained.AddScalar("t");
  EXPECT_THAT(InputErrorOf([&] { WriteSdpaSparse(unconstrained, out); }),
              HasSubstr("no constraint"));
  unconstrained.AddLmi("t", unconstrained.Var(VariableId{0}));
  EXPECT_THAT(InputErrorOf([&] { SaveSdpaSparse(unconstrained, "/nonexistent-dir/x.dat-s"); }),
              HasSubstr("/nonexistent-dir/x.dat-s: cannot open"));
}

// max t s.t. -(A'P + PA) - t I >= 0, P - t I >= 0, tr(P) = n, posed as
// min -t (x = P's upper triangle, then t).
LmiProblem CommonLyapunov(const Eigen::MatrixXd& A) {
  const int n = static_cast<int>(A.rows());
  LmiProblem problem;
  const VariableId p = problem.AddSymmetric("P", n);
  const VariableId t = problem.AddScalar("t");
  const LmiExpression P = problem.Var(p);
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  problem.AddLmi("decrease", -(A.transpose() * P + P * A) - problem.Scaled(t, I));
  problem.AddLmi("positive", P - problem.Scaled(t, I));
  LmiExpression trace = LmiExpression::Constant(Eigen::MatrixXd::Constant(1, 1, -n));
  for (int i = 0; i < n; ++i) trace += I.row(i) * P * I.col(i);
  problem.AddEquality("trace", trace);
  problem.SetObjective(-problem.TraceFunctional(t, Eigen::MatrixXd::Ones(1, 1)));
  return problem;
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

using testing::NumberAfter;

bool Executable(const char* path) { return ::access(path, X_OK) == 0; }

struct PeerOptimum {
  double primal = std::nan("");
  double dual = std::nan("");
};

std::string TempPath(const std::string& name) {
  return ::testing::TempDir() + "lpv_sdpa_" + std::to_string(::getpid()) + "_" + name;
}

// Runs `csdp FILE SOLFILE` and reads the objective values from its stdout
// (printed with 8 significant digits: 5e-8 relative rounding).
PeerOptimum RunCsdp(const std::string& data) {
  const std::string log = data + ".csdp.log";
  const std::string command =
      "/usr/bin/csdp '" + data + "' '" + data + ".sol' > '" + log + "' 2>&1";
  const int rc = std::system(command.c_str());
  EXPECT_TRUE(WIFEXITED(rc) && WEXITSTATUS(rc) == 0) << command << "\n" << ReadFile(log);
  const std::string text = ReadFile(log);
  PeerOptimum o;
  o.primal = NumberAfter(text, "Primal objective value:").value_or(std::nan(""));
  o.dual = NumberAfter(text, "Dual objective value:").value_or(std::nan(""));
  return o;
}

// Runs `sdpa -ds FILE -o OUT` and reads objValPrimal / objValDual from OUT.
PeerOptimum RunSdpa(const std::string& data) {
  const std::string out = data + ".sdpa.out";
  const std::string command = "cd '" + ::testing::TempDir() + "' && /usr/bin/sdpa -ds '" + data +
                              "' -o '" + out + "' > '" + data + ".sdpa.log' 2>&1";
  const int rc = std::system(command.c_str());
  EXPECT_TRUE(WIFEXITED(rc)) << command;
  const std::string text = ReadFile(out);
  // SDPA ends in pdOPT or, on these problems, often in pdFEAS: the equality
  // tr(P) = n is exported as a pair of opposite inequalities (an LP block with
  // no interior), and SDPA's default stopping rule then ends with a relative
  // gap of a few 1e-7 (measured: 3e-7 to 4.4e-7). Both are accepted when the
  // reported gap is at most 1e-6, the agreement the caller then checks.
  const bool optimal = text.find("phase.value  = pdOPT") != std::string::npos;
  const bool feasible = text.find("phase.value  = pdFEAS") != std::string::npos;
  EXPECT_TRUE(optimal || feasible) << text;
  EXPECT_LE(NumberAfter(text, "relative gap =").value_or(1.0), 1e-6) << text;
  PeerOptimum o;
  o.primal = NumberAfter(text, "objValPrimal =").value_or(std::nan(""));
  o.dual = NumberAfter(text, "objValDual   =").value_or(std::nan(""));
  return o;
}

// Exports the common-Lyapunov problem of A, solves it with csdp (and sdpa when
// installed), checks that each solver's primal and dual objectives agree and
// that the two solvers agree, all to 1e-6 relative (both stop at a relative
// duality gap of ~1e-8 by default, so 1e-6 leaves 100x room), and returns
// t* = -(optimal value).
double PeerOptimalMargin(const Eigen::MatrixXd& A, const std::string& name) {
  const std::string path = TempPath(name + ".dat-s");
  SaveSdpaSparse(CommonLyapunov(A), path);
  const PeerOptimum csdp = RunCsdp(path);
  auto close = [](double a, double b) {
    return std::fabs(a - b) <= 1e-6 * std::max({1.0, std::fabs(a), std::fabs(b)});
  };
  EXPECT_TRUE(close(csdp.primal, csdp.dual)) << csdp.primal << " vs " << csdp.dual;
  std::cout << std::setprecision(10) << "[ csdp  ] " << name << ": primal " << csdp.primal
            << ", dual " << csdp.dual << "\n";
  if (Executable("/usr/bin/sdpa")) {
    const PeerOptimum sdpa = RunSdpa(path);
    std::cout << "[ sdpa  ] " << name << ": primal " << sdpa.primal << ", dual " << sdpa.dual
              << "\n";
    EXPECT_TRUE(close(sdpa.primal, sdpa.dual)) << sdpa.primal << " vs " << sdpa.dual;
    EXPECT_TRUE(close(sdpa.primal, csdp.primal)) << sdpa.primal << " vs " << csdp.primal;
    EXPECT_TRUE(close(sdpa.dual, csdp.dual)) << sdpa.dual << " vs " << csdp.dual;
  }
  for (const char* suffix : {"", ".sol", ".csdp.log", ".sdpa.out", ".sdpa.log"}) {
    std::remove((path + suffix).c_str());
  }
  return -0.5 * (csdp.primal + csdp.dual);
}

// For A = [[a, w], [-w, a]] (a multiple of the identity plus a skew part S):
// tr(-(A'P + PA)) = -2a tr(P) - 2 tr(SP) = -2 a n (tr(SP) = 0 for P
// symmetric and S skew), so -(A'P + PA) >= t I forces t <= -2a; P = I attains
// t = min(-2a, 1). Hence t* = -2a exactly whenever -2a <= 1.
TEST(SdpaExportTest, CsdpAndSdpaFindTheClosedFormMarginOfRotations) {
  if (!Executable("/usr/bin/csdp")) GTEST_SKIP() << "/usr/bin/csdp not installed";
  // Stable (eigenvalues -0.3 +- 2i): t* = 0.6. Unstable (0.3 +- 2i): t* = -0.6.
  // Tolerance 1e-6: the solvers' relative accuracy with margin (see above).
  EXPECT_NEAR(PeerOptimalMargin(Mat2(-0.3, 2.0, -2.0, -0.3), "stable_rotation"), 0.6, 1e-6);
  EXPECT_NEAR(PeerOptimalMargin(Mat2(0.3, 2.0, -2.0, 0.3), "unstable_rotation"), -0.6, 1e-6);
}

// t(P) = min(lambda_min(-(A'P + PA)), lambda_min(P)) for symmetric 2x2 P.
double MarginOf(const Eigen::MatrixXd& A, const Eigen::MatrixXd& P) {
  auto lambda_min = [](const Eigen::MatrixXd& M) {
    const double mean = 0.5 * (M(0, 0) + M(1, 1));
    const double half = 0.5 * (M(0, 0) - M(1, 1));
    return mean - std::sqrt(half * half + M(0, 1) * M(0, 1));
  };
  return std::min(lambda_min(-(A.transpose() * P + P * A)), lambda_min(P));
}

// A = [[0, 1], [-2, -3]] (eigenvalues -1, -2) has no closed form, so t* is
// bracketed independently. With tr(P) = 2 write P = [[1 + a, b], [b, 1 - a]].
// t* > 0 (the Lyapunov solution below is feasible with t > 0) implies P >= 0,
// hence |a|, |b| <= 1. t(a, b) is Lipschitz in (a, b) with constant
// Lip = max(2 |A|_2, 1), since |dP|_2 = |(da, db)|. On a grid of spacing h
// over [-1, 1]^2 every point is within h / sqrt(2) of a grid point, so
//   max_grid t <= t* <= max_grid t + Lip h / sqrt(2).
TEST(SdpaExportTest, CsdpOptimumOfAHurwitzMatrixLiesInAnIndependentBracket) {
  if (!Executable("/usr/bin/csdp")) GTEST_SKIP() << "/usr/bin/csdp not installed";
  const Eigen::MatrixXd A = Mat2(0.0, 1.0, -2.0, -3.0);
  // Lyapunov equation A'P + PA = -I, solved by hand: P = [[1.25, 0.25],
  // [0.25, 0.25]] (check: the residual is exactly zero in binary).
  const Eigen::MatrixXd lyapunov = Mat2(1.25, 0.25, 0.25, 0.25);
  ASSERT_EQ(A.transpose() * lyapunov + lyapunov * A, -Eigen::MatrixXd::Identity(2, 2));
  const double t_lyapunov = MarginOf(A, lyapunov * (2.0 / lyapunov.trace()));
  ASSERT_GT(t_lyapunov, 0.0);

  const int steps = 1000;
  const double h = 2.0 / steps;
  double grid_max = -std::numeric_limits<double>::infinity();
  for (int i = 0; i <= steps; ++i) {
    for (int j = 0; j <= steps; ++j) {
      const double a = -1.0 + i * h;
      const double b = -1.0 + j * h;
      grid_max = std::max(grid_max, MarginOf(A, Mat2(1.0 + a, b, b, 1.0 - a)));
    }
  }
  const double lip = std::max(2.0 * Eigen::JacobiSVD<Eigen::MatrixXd>(A).singularValues()(0), 1.0);
  const double upper = grid_max + lip * h / std::sqrt(2.0);

  const double t_star = PeerOptimalMargin(A, "hurwitz");
  std::cout << std::setprecision(10) << "[ bracket ] t_lyapunov " << t_lyapunov << " <= grid "
            << grid_max << " <= t* = " << t_star << " <= " << upper << "\n";
  // 1e-7 below the grid maximum: the solver's relative accuracy (1e-8 gap)
  // and rounding in the grid's eigenvalues (~1e-15) with room to spare.
  EXPECT_GE(t_star, grid_max - 1e-7);
  EXPECT_LE(t_star, upper);
  EXPECT_GE(t_star, t_lyapunov);
}

}  // namespace
}  // namespace lpv
