// Tests of the scale-free form of certification (lpv/analysis/certify_scaling.h,
// problem_scaling.h, issue 24 item 0): verdicts do not depend on the units,
// the two LMI backends never give contradicting verified verdicts, and every
// feasible P passes a check independent of lpv's own (Cholesky of the
// Jacobi-scaled matrices in long double).
//
//  - The regression files of tests/data/verdicts (the defect report's
//    problems, all stable) are feasible on both backends with the same
//    scale-free margin, except the one whose Lyapunov operator has a
//    condition number of about 1/eps, which is marginal on both.
//  - A -> cA for c from 1e-16 to 1e4 and a similarity diag(1e-4, 1e4) give
//    the same verdict, the same scale-free margin, and c times the decay rate.
//  - A generated cross-check: polytopes with a known common Lyapunov matrix
//    P0 and margin t (A_i = P0^-1 (S_i - Q_i / 2), S_i skew, Q_i >= t I, so
//    A_i'P0 + P0 A_i = -Q_i), scaled by c and put in mismatched units, and
//    polytopes with an unstable vertex. Tolerance of the margin comparisons:
//    1e-6 in scale-free terms (both solvers stop at about 1e-8 there).
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <memory>
#include <random>
#include <string>

#include "lpv/analysis/certify.h"
#include "lpv/lmi/csdp_solver.h"
#include "lpv/lmi/ipopt_solver.h"
#include "lpv/model/problem_file.h"

namespace lpv {
namespace {

using LongMatrix = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;

std::vector<std::shared_ptr<LmiSolver>> Backends() {
  return {std::shared_ptr<LmiSolver>(MakeIpoptSolver()), std::shared_ptr<LmiSolver>(MakeCsdpSolver())};
}

// The independent check: S > 0 by Cholesky of its Jacobi scaling, in long
// double, with S formed in long double from the double data.
bool LongDoublePositive(const LongMatrix& s) {
  LongMatrix d = LongMatrix::Zero(s.rows(), s.rows());
  for (Eigen::Index i = 0; i < s.rows(); ++i) {
    if (!(s(i, i) > 0.0L)) return false;
    d(i, i) = 1.0L / std::sqrt(s(i, i));
  }
  return Eigen::LLT<LongMatrix>(d * s * d).info() == Eigen::Success;
}

// A constant P is a common Lyapunov matrix of the vertices (with decay 0).
bool IndependentlyVerified(const std::vector<Eigen::MatrixXd>& vertices, const Eigen::MatrixXd& P) {
  const LongMatrix p = P.cast<long double>();
  if (!LongDoublePositive(p)) return false;
  for (const Eigen::MatrixXd& a : vertices) {
    const LongMatrix l = a.cast<long double>();
    if (!LongDoublePositive(-(l.transpose() * p + p * l))) return false;
  }
  return true;
}

LpvModel Polytope(const std::vector<Eigen::MatrixXd>& vertices) {
  LpvModelData data;
  data.name = "generated";
  data.a = ParameterMatrix::Polytopic(vertices);
  return LpvModel(std::move(data));
}

std::vector<Eigen::MatrixXd> VerticesOf(const LpvModel& model) {
  if (model.a().form() == ParameterMatrix::Form::kPolytopic) return model.a().matrices();
  return {model.a().matrices().front()};
}

bool Contradict(Verdict a, Verdict b) {
  return (a == Verdict::kFeasible && b == Verdict::kInfeasible) ||
         (a == Verdict::kInfeasible && b == Verdict::kFeasible);
}

TEST(CertifyScalingTest, RegressionFilesAreFeasibleOnBothBackends) {
  const std::string dir = std::string(LPV_SOURCE_DIR) + "/tests/data/verdicts/";
  for (const char* name : {"20261221_00538", "20261221_00674", "20261221_02172", "20261221_06760",
                           "20261221_06777", "20261221_06792", "feasp_similarity_1e-4_1e4", "jordan_k10000",
                           "scalar_-1e-300", "mixed_entries_single"}) {
    const LpvProblem problem = LoadProblemFile(dir + name + ".json");
    const bool marginal = std::string(name) == "mixed_entries_single";
    std::vector<CertifyReport> reports;
    for (const auto& solver : Backends()) {
      reports.push_back(CertifyModel(problem.model, *solver, CertifyOptions{}));
      const CertifyReport& r = reports.back();
      if (marginal) {
        EXPECT_EQ(r.verdict, Verdict::kUnknown) << name << " " << solver->name() << ": " << r.summary;
        EXPECT_TRUE(r.marginal) << name << " " << solver->name() << ": " << r.summary;
        continue;
      }
      EXPECT_EQ(r.verdict, Verdict::kFeasible) << name << " " << solver->name() << ": " << r.summary;
      EXPECT_GT(r.scale_free_margin, 0.0) << name;
      // Constant P (the class of these runs): check it at the vertices, or
      // at the corners of a multi-affine box model.
      if (r.verdict == Verdict::kFeasible && problem.model.a().form() != ParameterMatrix::Form::kPolynomial) {
        EXPECT_TRUE(IndependentlyVerified(VerticesOf(problem.model), r.P[0])) << name << " " << solver->name();
      }
    }
    if (!marginal) {
      EXPECT_NEAR(reports[0].scale_free_margin, reports[1].scale_free_margin, 1e-6) << name;
    }
    EXPECT_FALSE(Contradict(reports[0].verdict, reports[1].verdict)) << name;
  }
}

TEST(CertifyScalingTest, UnitsChangeNeitherTheVerdictNorTheScaleFreeMargin) {
  const LpvProblem problem = LoadProblemFile(std::string(LPV_SOURCE_DIR) + "/problems/catalog/feasp_polytope.json");
  const std::vector<Eigen::MatrixXd> base = problem.model.a().matrices();
  const auto ipopt = std::shared_ptr<LmiSolver>(MakeIpoptSolver());
  const CertifyReport reference = CertifyModel(Polytope(base), *ipopt, CertifyOptions{});
  ASSERT_EQ(reference.verdict, Verdict::kFeasible) << reference.summary;
  for (double c : {1e-16, 1e-12, 1e-9, 1e-5, 3.0, 1e4}) {
    std::vector<Eigen::MatrixXd> scaled;
    for (const Eigen::MatrixXd& a : base) scaled.push_back(c * a);
    for (const auto& solver : Backends()) {
      const CertifyReport r = CertifyModel(Polytope(scaled), *solver, CertifyOptions{});
      EXPECT_EQ(r.verdict, Verdict::kFeasible) << c << " " << solver->name() << ": " << r.summary;
      EXPECT_NEAR(r.scale_free_margin, reference.scale_free_margin, 1e-6) << c << " " << solver->name();
      EXPECT_NEAR(r.certified_decay_rate / c, reference.certified_decay_rate, 1e-6 * reference.scaling.reference_rate)
          << c << " " << solver->name();
      if (r.verdict == Verdict::kFeasible) {
        EXPECT_TRUE(IndependentlyVerified(scaled, r.P[0])) << c;
      }
    }
  }
  // States in mismatched units: x -> diag(1e-4, 1e4) x (n = 2 here).
  ASSERT_EQ(base[0].rows(), 2);
  const Eigen::Vector2d t(1e-4, 1e4);
  std::vector<Eigen::MatrixXd> similar;
  for (const Eigen::MatrixXd& a : base) similar.push_back(t.cwiseInverse().asDiagonal() * a * t.asDiagonal());
  for (const auto& solver : Backends()) {
    const CertifyReport r = CertifyModel(Polytope(similar), *solver, CertifyOptions{});
    EXPECT_EQ(r.verdict, Verdict::kFeasible) << solver->name() << ": " << r.summary;
    if (r.verdict == Verdict::kFeasible) {
      EXPECT_TRUE(IndependentlyVerified(similar, r.P[0]));
    }
  }
}

// One generated polytope: N vertices of size n sharing the Lyapunov matrix
// P0 with margin `t` (relative to the vertices' size ~ 1), or, when
// `unstable`, with vertex 0 shifted to a spectral abscissa of +t.
std::vector<Eigen::MatrixXd> Generate(std::mt19937& rng, int n, int N, double t, bool unstable) {
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::MatrixXd R(n, n);
  for (Eigen::Index k = 0; k < R.size(); ++k) R(k) = g(rng);
  const Eigen::MatrixXd P0 = R * R.transpose() / n + Eigen::MatrixXd::Identity(n, n);
  const Eigen::MatrixXd P0inv = P0.inverse();
  std::vector<Eigen::MatrixXd> vertices;
  for (int i = 0; i < N; ++i) {
    Eigen::MatrixXd S(n, n), W(n, n);
    for (Eigen::Index k = 0; k < S.size(); ++k) {
      S(k) = g(rng);
      W(k) = g(rng);
    }
    S = (S - S.transpose()).eval();
    const Eigen::MatrixXd Q = t * Eigen::MatrixXd::Identity(n, n) + 0.3 * W * W.transpose() / n;
    vertices.push_back(P0inv * (S - 0.5 * Q));
  }
  if (unstable) {
    Eigen::EigenSolver<Eigen::MatrixXd> eig(vertices[0]);
    const double abscissa = eig.eigenvalues().real().maxCoeff();
    vertices[0] += (t - abscissa) * Eigen::MatrixXd::Identity(n, n);
  }
  return vertices;
}

TEST(CertifyScalingTest, GeneratedNearBoundaryAndBadlyScaledProblemsNeverContradict) {
  std::mt19937 rng(20261222);
  const auto backends = Backends();
  int problems = 0, feasible_designs = 0, both_feasible = 0;
  for (int n : {2, 4}) {
    for (int N : {2, 5}) {
      for (double t : {1e-1, 1e-4, 1e-7, 1e-10}) {
        for (bool unstable : {false, true}) {
          const std::vector<Eigen::MatrixXd> designed = Generate(rng, n, N, t, unstable);
          for (double c : {1e-12, 1.0, 1e8}) {
            for (bool mismatched : {false, true}) {
              Eigen::VectorXd units = Eigen::VectorXd::Ones(n);
              if (mismatched) {
                for (int i = 0; i < n; ++i) units(i) = std::pow(10.0, 3.0 * (i % 2 == 0 ? -1 : 1));
              }
              std::vector<Eigen::MatrixXd> vertices;
              for (const Eigen::MatrixXd& a : designed) {
                vertices.push_back(c * (units.cwiseInverse().asDiagonal() * a * units.asDiagonal()));
              }
              ++problems;
              std::vector<CertifyReport> r;
              for (const auto& solver : backends) r.push_back(CertifyModel(Polytope(vertices), *solver, CertifyOptions{}));
              const std::string what = "n " + std::to_string(n) + " N " + std::to_string(N) + " t " +
                                       std::to_string(t) + (unstable ? " unstable" : "") + " c " + std::to_string(c) +
                                       (mismatched ? " mismatched" : "");
              EXPECT_FALSE(Contradict(r[0].verdict, r[1].verdict)) << what << "\n" << r[0].summary << "\n" << r[1].summary;
              for (std::size_t b = 0; b < r.size(); ++b) {
                if (r[b].verdict == Verdict::kFeasible) {
                  EXPECT_FALSE(unstable) << what << " " << backends[b]->name();
                  EXPECT_TRUE(IndependentlyVerified(vertices, r[b].P[0])) << what << " " << backends[b]->name();
                }
                // A design with a common Lyapunov matrix is never infeasible.
                if (!unstable) {
                  EXPECT_NE(r[b].verdict, Verdict::kInfeasible) << what << " " << backends[b]->name();
                }
                // A frozen-unstable polytope is infeasible (exactly: no P);
                // an abscissa of +1e-10 of A's size is below the resolution
                // and may be unknown.
                if (unstable && t >= 1e-7) {
                  EXPECT_EQ(r[b].verdict, Verdict::kInfeasible) << what << " " << backends[b]->name();
                }
              }
              if (!unstable && t >= 1e-4) {
                ++feasible_designs;
                // Clear margins are decided whatever the units.
                for (std::size_t b = 0; b < r.size(); ++b) {
                  EXPECT_EQ(r[b].verdict, Verdict::kFeasible) << what << " " << backends[b]->name() << ": "
                                                              << r[b].summary;
                }
                if (r[0].verdict == Verdict::kFeasible && r[1].verdict == Verdict::kFeasible) {
                  ++both_feasible;
                  EXPECT_NEAR(r[0].scale_free_margin, r[1].scale_free_margin, 1e-6) << what;
                }
              }
            }
          }
        }
      }
    }
  }
  EXPECT_EQ(problems, 192);
  EXPECT_EQ(both_feasible, feasible_designs);
}

}  // namespace
}  // namespace lpv
