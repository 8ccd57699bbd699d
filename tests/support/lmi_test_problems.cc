#include "tests/support/lmi_test_problems.h"

#include <Eigen/Dense>
#include <algorithm>
#include <limits>
#include <random>
#include <string>

namespace lpv::testing {

using Eigen::MatrixXd;

MatrixXd LyapunovSolution(const MatrixXd& A, const MatrixXd& Q) {
  const Eigen::Index n = A.rows();
  MatrixXd K = MatrixXd::Zero(n * n, n * n);
  const MatrixXd I = MatrixXd::Identity(n, n);
  // vec(A'P) = (I (x) A') vec(P); vec(PA) = (A' (x) I) vec(P).
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < n; ++j) {
      K.block(i * n, j * n, n, n) += I(i, j) * A.transpose();
      K.block(i * n, j * n, n, n) += A(j, i) * I;
    }
  }
  const Eigen::VectorXd q = Eigen::Map<const Eigen::VectorXd>(Q.data(), n * n);
  const Eigen::VectorXd p = K.fullPivLu().solve(-q);
  return Eigen::Map<const MatrixXd>(p.data(), n, n);
}

double MinLmiEigenvalue(const LmiProblem& problem, const Eigen::VectorXd& x) {
  double worst = std::numeric_limits<double>::infinity();
  for (const LmiConstraint& lmi : problem.lmis()) {
    const MatrixXd F = problem.Evaluate(lmi.F, x);
    const MatrixXd S = F - lmi.margin * MatrixXd::Identity(F.rows(), F.cols());
    Eigen::SelfAdjointEigenSolver<MatrixXd> eig(S, Eigen::EigenvaluesOnly);
    worst = std::min(worst, eig.eigenvalues().minCoeff());
  }
  return worst;
}

std::unique_ptr<MarginProblem> MakeMarginProblem(const std::vector<MatrixXd>& A, double kappa,
                                                 LmiRole role) {
  auto mp = std::make_unique<MarginProblem>();
  LmiProblem& p = mp->problem;
  const Eigen::Index n = A.front().rows();
  mp->P = p.AddSymmetric("P", static_cast<int>(n));
  mp->t = p.AddScalar("t");
  const LmiExpression P = p.Var(mp->P);
  const MatrixXd I = MatrixXd::Identity(n, n);
  p.AddLmi("P >= I", P - LmiExpression::Constant(I));
  p.AddLmi("P <= kappa I", LmiExpression::Constant(kappa * I) - P);
  p.AddLmi("t <= 1", LmiExpression::Constant(MatrixXd::Ones(1, 1)) - p.Var(mp->t));
  for (std::size_t i = 0; i < A.size(); ++i) {
    p.AddLmi("vertex " + std::to_string(i), -(A[i].transpose() * P + P * A[i]) - p.Scaled(mp->t, I),
             0.0, role);
  }
  Eigen::VectorXd c = Eigen::VectorXd::Zero(p.num_scalars());
  c(p.variable(mp->t).offset) = -1.0;
  p.SetObjective(c);
  return mp;
}

std::unique_ptr<RateBoundedProblem> MakeRateBoundedProblem(const MatrixXd& A0,
                                                           const MatrixXd& A1, int points,
                                                           double nu, double kappa,
                                                           LmiRole role) {
  auto rp = std::make_unique<RateBoundedProblem>();
  LmiProblem& p = rp->problem;
  const Eigen::Index n = A0.rows();
  rp->P0 = p.AddSymmetric("P0", static_cast<int>(n));
  rp->P1 = p.AddSymmetric("P1", static_cast<int>(n));
  rp->t = p.AddScalar("t");
  const LmiExpression P0 = p.Var(rp->P0);
  const LmiExpression P1 = p.Var(rp->P1);
  const MatrixXd I = MatrixXd::Identity(n, n);
  p.AddLmi("t <= 1", LmiExpression::Constant(MatrixXd::Ones(1, 1)) - p.Var(rp->t));
  for (int i = 0; i < points; ++i) {
    const double rho = points == 1 ? 0.0 : -1.0 + 2.0 * i / (points - 1);
    const MatrixXd A = A0 + rho * A1;
    const LmiExpression P = P0 + rho * P1;
    const std::string at = "rho = " + std::to_string(rho);
    p.AddLmi("P >= I at " + at, P - LmiExpression::Constant(I), 0.0, role);
    p.AddLmi("P <= kappa I at " + at, LmiExpression::Constant(kappa * I) - P, 0.0, role);
    for (double v : {-nu, nu}) {
      p.AddLmi("decrease at " + at + ", rate " + std::to_string(v),
               -(A.transpose() * P + P * A + v * P1) - p.Scaled(rp->t, I), 0.0, role);
    }
  }
  Eigen::VectorXd c = Eigen::VectorXd::Zero(p.num_scalars());
  c(p.variable(rp->t).offset) = -1.0;
  p.SetObjective(c);
  return rp;
}

std::vector<MatrixXd> RandomPolytope(int n, int N, double shift, double spread,
                                     std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g;
  MatrixXd A0 = MatrixXd::NullaryExpr(n, n, [&] { return g(rng); });
  A0 -= (A0.eigenvalues().real().maxCoeff() + shift) * MatrixXd::Identity(n, n);
  std::vector<MatrixXd> out;
  for (int i = 0; i < N; ++i) {
    out.push_back(A0 + spread * MatrixXd::NullaryExpr(n, n, [&] { return g(rng); }));
  }
  return out;
}

}  // namespace lpv::testing
