#include "lpv/lmi/verdict.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "lpv/core/error.h"
#include "lpv/lmi/definiteness.h"

namespace lpv {
namespace {

constexpr const char* kOptionsSource = "verdict options";
constexpr const char* kFeasibilitySource = "feasibility check";
constexpr const char* kCertificateSource = "infeasibility certificate";
constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kInf = std::numeric_limits<double>::infinity();

// Rounding-allowance factors (see the comments where they are used).
constexpr double kEigenvalueAllowanceFactor = 10.0;
constexpr double kCertificateAllowanceFactor = 1e3;

/// "%.1e" of a value, for the one-line reports.
std::string Short(double value) {
  if (std::isnan(value)) return "NaN";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.1e", value);
  return buffer;
}

void ValidateOptions(const VerdictOptions& options) {
  if (!(options.min_certified_radius > 0.0)) {
    ThrowInputError(kOptionsSource, "min_certified_radius", "must be > 0",
                    FormatNumber(options.min_certified_radius));
  }
  if (!(options.equality_tolerance >= 0.0) || std::isinf(options.equality_tolerance)) {
    ThrowInputError(kOptionsSource, "equality_tolerance", "must be finite and >= 0",
                    FormatNumber(options.equality_tolerance));
  }
}

/// What is wrong with a certificate's matrices (as an InputError message),
/// or "" when they have the right count and sizes and are finite.
std::string CertificateInputProblem(const LmiProblem& problem,
                                    const std::vector<Eigen::MatrixXd>& Z) {
  const std::vector<LmiConstraint>& lmis = problem.lmis();
  if (Z.size() != lmis.size()) {
    return InputErrorMessage(
        kCertificateSource, "Z", "must have one matrix per LMI",
        std::to_string(Z.size()) + " matrices, " + std::to_string(lmis.size()) + " LMIs");
  }
  for (std::size_t i = 0; i < Z.size(); ++i) {
    const Eigen::Index n = lmis[i].F.rows();
    const std::string field = "Z[" + std::to_string(i) + "] (lmi '" + lmis[i].name + "')";
    if (Z[i].rows() != n || Z[i].cols() != n) {
      return InputErrorMessage(kCertificateSource, field,
                               "must be " + std::to_string(n) + "x" + std::to_string(n),
                               std::to_string(Z[i].rows()) + "x" + std::to_string(Z[i].cols()));
    }
    if (!Z[i].allFinite()) {
      return InputErrorMessage(kCertificateSource, field, "has a NaN or inf entry");
    }
  }
  return "";
}

/// The eigenvalue check of one LMI at x (see CheckFeasible).
LmiFeasibility CheckOneLmi(const LmiProblem& problem, const LmiConstraint& lmi,
                           const Eigen::VectorXd& x) {
  LmiFeasibility item;
  item.name = lmi.name;
  item.size = static_cast<int>(lmi.F.rows());
  if (item.size == 0) {
    // A 0 x 0 inequality constrains nothing.
    item.slack = kInf;
    item.scaled_slack = kInf;
    item.cholesky_ok = true;
    item.passed = true;
    return item;
  }
  Eigen::MatrixXd F = problem.Evaluate(lmi.F, x);
  if (!F.allFinite()) {
    item.slack = -kInf;
    item.scaled_slack = -kInf;
    item.rounding_allowance = kInf;
    return item;
  }
  F = (0.5 * (F + F.transpose())).eval();
  const Eigen::Index n = F.rows();
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  const Eigen::MatrixXd S = F - lmi.margin * I;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> plain(S, Eigen::EigenvaluesOnly);
  if (plain.info() != Eigen::Success) {
    item.slack = -kInf;
    item.scaled_slack = -kInf;
    item.rounding_allowance = kInf;
    return item;
  }
  item.slack = plain.eigenvalues()(0);  // lambda_min(F - m I), for reports
  // A positive definite S has a positive diagonal.
  const double smallest_diagonal = S.diagonal().minCoeff();
  if (!(smallest_diagonal > 0.0)) {
    item.scaled_slack = smallest_diagonal;
    item.rounding_allowance = 0.0;
    return item;
  }
  // Rounding: each computed entry of F is within gamma(chain) |F|_mag of the
  // exact one (LmiProblem::EvaluateBound); the symmetrisation and the
  // subtraction of m I add one rounding each (two more in the chain, and m
  // on the diagonal of the magnitude).
  LmiProblem::EvaluationBound bound = problem.EvaluateBound(lmi.F, x);
  Eigen::MatrixXd magnitude = 0.5 * (bound.magnitude + bound.magnitude.transpose());
  magnitude.diagonal().array() += lmi.margin;
  const double gamma = RoundingGamma(bound.chain + 2);
  // Jacobi scaling H = Delta S Delta with Delta = diag(~ S_ii^-1/2), powers of
  // two: S > 0 iff H > 0, H is computed exactly, and its unit-size diagonal
  // makes the test independent of the units of the rows (a slow and a fast
  // mode, states in different units). The exact H differs from the computed
  // one by at most gamma Delta |F|_mag Delta entrywise, whose spectral norm is
  // below its Frobenius norm; a backward-stable symmetric eigensolver returns
  // the eigenvalues of H + E with ||E||_2 of the order of n eps ||H||
  // (10 n eps ||H|| with a safety factor of 10). The scaled smallest
  // eigenvalue must exceed both.
  Eigen::VectorXd delta(n);
  for (Eigen::Index i = 0; i < n; ++i) delta(i) = InverseSqrtPowerOfTwo(S(i, i));
  const Eigen::MatrixXd H = delta.asDiagonal() * S * delta.asDiagonal();
  const double data_error = gamma * (delta.asDiagonal() * magnitude * delta.asDiagonal()).norm();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(H, Eigen::EigenvaluesOnly);
  if (eig.info() != Eigen::Success) {
    item.scaled_slack = -kInf;
    item.rounding_allowance = kInf;
    return item;
  }
  const double lambda_min = eig.eigenvalues()(0);
  const double norm_H = std::max(std::fabs(lambda_min), std::fabs(eig.eigenvalues()(n - 1)));
  item.scaled_slack = lambda_min;
  item.rounding_allowance =
      kEigenvalueAllowanceFactor * static_cast<double>(n) * kEps * norm_H + data_error;
  // Second, independent test: H - delta I must have a Cholesky factor (a
  // positive pivot at every step); it must agree with the eigenvalue test.
  Eigen::LLT<Eigen::MatrixXd> llt(H - item.rounding_allowance * I);
  item.cholesky_ok = llt.info() == Eigen::Success;
  item.passed = item.scaled_slack > item.rounding_allowance && item.cholesky_ok;
  return item;
}

/// Largest absolute row sum of a row-major sparse matrix.
double InfinityNorm(const Eigen::SparseMatrix<double, Eigen::RowMajor>& A) {
  double norm = 0.0;
  for (int row = 0; row < A.outerSize(); ++row) {
    double sum = 0.0;
    for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(A, row); it; ++it) {
      sum += std::fabs(it.value());
    }
    norm = std::max(norm, sum);
  }
  return norm;
}

/// <S, Z> for a sparse S and a dense Z of the same size.
double InnerProduct(const Eigen::SparseMatrix<double>& S, const Eigen::MatrixXd& Z) {
  double sum = 0.0;
  for (int outer = 0; outer < S.outerSize(); ++outer) {
    for (Eigen::SparseMatrix<double>::InnerIterator it(S, outer); it; ++it) {
      sum += it.value() * Z(it.row(), it.col());
    }
  }
  return sum;
}

std::string Join(const std::vector<std::string>& parts, const std::string& separator) {
  std::string joined;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    if (i > 0) joined += separator;
    joined += parts[i];
  }
  return joined;
}

}  // namespace

const char* VerdictName(Verdict verdict) {
  switch (verdict) {
    case Verdict::kFeasible:
      return "feasible";
    case Verdict::kInfeasible:
      return "infeasible";
    case Verdict::kUnknown:
      return "unknown";
  }
  return "unknown";
}

FeasibilityCheck CheckFeasible(const LmiProblem& problem, const Eigen::VectorXd& x,
                               const VerdictOptions& options) {
  ValidateOptions(options);
  if (x.size() != problem.num_scalars()) {
    ThrowInputError(kFeasibilitySource, "x", "must have num_scalars() entries",
                    std::to_string(x.size()) + " entries, " +
                        std::to_string(problem.num_scalars()) + " scalars");
  }
  FeasibilityCheck result;
  result.worst_slack = kInf;
  std::vector<std::string> failures;
  int failed_lmis = 0;
  for (std::size_t i = 0; i < problem.lmis().size(); ++i) {
    LmiFeasibility item = CheckOneLmi(problem, problem.lmis()[i], x);
    if (result.worst_lmi < 0 || item.slack < result.worst_slack) {
      result.worst_slack = item.slack;
      result.worst_lmi = static_cast<int>(i);
    }
    if (!item.passed) ++failed_lmis;
    result.lmis.push_back(std::move(item));
  }
  if (failed_lmis > 0) {
    // Name the failing LMI of smallest slack (the worst one when it fails).
    int shown = -1;
    for (std::size_t i = 0; i < result.lmis.size(); ++i) {
      if (result.lmis[i].passed) continue;
      if (shown < 0 || result.lmis[i].slack < result.lmis[static_cast<std::size_t>(shown)].slack) {
        shown = static_cast<int>(i);
      }
    }
    const LmiFeasibility& f = result.lmis[static_cast<std::size_t>(shown)];
    std::string text = "lmi '" + f.name + "' slack " + Short(f.slack);
    if (f.scaled_slack > f.rounding_allowance && !f.cholesky_ok) {
      text += " but its Cholesky factorisation failed";
    } else {
      text += " (scaled " + Short(f.scaled_slack) + ") <= rounding allowance " + Short(f.rounding_allowance);
    }
    text += " (" + std::to_string(failed_lmis) + " of " + std::to_string(result.lmis.size()) +
            " LMIs fail)";
    failures.push_back(text);
  }

  const LinearEqualities eq = problem.EqualityRows();
  result.equalities_passed = true;
  if (eq.b.size() > 0) {
    const Eigen::VectorXd residual = eq.A * x + eq.b;
    const double x_inf = x.size() > 0 ? x.cwiseAbs().maxCoeff() : 0.0;
    const double scale = std::max({1.0, eq.b.cwiseAbs().maxCoeff(), InfinityNorm(eq.A) * x_inf});
    result.equality_allowance = options.equality_tolerance * scale;
    if (residual.allFinite() && x.allFinite()) {
      result.equality_residual = residual.cwiseAbs().maxCoeff();
      result.equalities_passed = result.equality_residual <= result.equality_allowance;
    } else {
      result.equality_residual = kInf;
      result.equalities_passed = false;
    }
    if (!result.equalities_passed) {
      failures.push_back("equality residual " + Short(result.equality_residual) + " > " +
                         Short(result.equality_allowance));
    }
  }
  result.passed = failed_lmis == 0 && result.equalities_passed;
  result.reason = Join(failures, "; ");
  return result;
}

CertificateCheck CheckInfeasibilityCertificate(const LmiProblem& problem,
                                               const std::vector<Eigen::MatrixXd>& Z,
                                               const VerdictOptions& options) {
  ValidateOptions(options);
  const std::string malformed = CertificateInputProblem(problem, Z);
  if (!malformed.empty()) throw InputError(malformed);

  const std::vector<LmiConstraint>& lmis = problem.lmis();
  const int num_scalars = problem.num_scalars();
  CertificateCheck result;
  result.residual = Eigen::VectorXd::Zero(num_scalars);

  // Projection onto the PSD cone: Z_i = V diag(max(lambda, 0)) V'.
  std::vector<Eigen::MatrixXd> projected(Z.size());
  double most_negative = 0.0;
  double largest = 0.0;
  double trace = 0.0;
  for (std::size_t i = 0; i < Z.size(); ++i) {
    const Eigen::Index n = Z[i].rows();
    if (n == 0) {
      projected[i] = Eigen::MatrixXd(0, 0);
      continue;
    }
    const Eigen::MatrixXd sym = 0.5 * (Z[i] + Z[i].transpose());
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(sym);
    if (eig.info() != Eigen::Success) {
      result.reason = "eigen-decomposition of Z[" + std::to_string(i) + "] failed";
      return result;
    }
    const Eigen::VectorXd& lambda = eig.eigenvalues();
    most_negative = std::min(most_negative, lambda.minCoeff());
    largest = std::max(largest, lambda.cwiseAbs().maxCoeff());
    const Eigen::VectorXd clipped = lambda.cwiseMax(0.0);
    trace += clipped.sum();
    const Eigen::MatrixXd& V = eig.eigenvectors();
    const Eigen::MatrixXd P = V * clipped.asDiagonal() * V.transpose();
    projected[i] = 0.5 * (P + P.transpose());
  }
  result.psd_violation = largest > 0.0 ? std::max(0.0, -most_negative) / largest : 0.0;
  result.trace = trace;
  if (!(trace > 0.0)) {
    result.reason = "all Z zero (no positive eigenvalue after projection onto the PSD cone)";
    return result;
  }
  for (Eigen::MatrixXd& P : projected) P /= trace;

  // g_k = sum_i <Z_i, F_ik>, c0 = sum_i <Z_i, F_i0 - m_i I>, and the data
  // scale sum_i ||Z_i||_F (||F_i0 - m_i I||_F + sum_k ||F_ik||_F) of tau.
  Eigen::VectorXd g = Eigen::VectorXd::Zero(num_scalars);
  double c0 = 0.0;
  double data_scale = 0.0;
  // For the rounding bound of r: per scalar k, the number of products summed
  // into r_k and the sum of their magnitudes.
  Eigen::VectorXd terms = Eigen::VectorXd::Zero(num_scalars);
  Eigen::VectorXd magnitude = Eigen::VectorXd::Zero(num_scalars);
  for (std::size_t i = 0; i < lmis.size(); ++i) {
    const AffineCoefficients co = problem.Coefficients(lmis[i].F);
    const Eigen::Index n = co.constant.rows();
    const Eigen::MatrixXd C0 = co.constant - lmis[i].margin * Eigen::MatrixXd::Identity(n, n);
    c0 += C0.cwiseProduct(projected[i]).sum();
    double norms = C0.norm();
    for (std::size_t s = 0; s < co.scalars.size(); ++s) {
      const int k = co.scalars[s];
      g(k) += InnerProduct(co.terms[s], projected[i]);
      norms += co.terms[s].norm();
      const Eigen::SparseMatrix<double>& F = co.terms[s];
      for (int col = 0; col < F.outerSize(); ++col) {
        for (Eigen::SparseMatrix<double>::InnerIterator it(F, col); it; ++it) {
          magnitude(k) += std::abs(it.value() * projected[i](it.row(), it.col()));
          terms(k) += 1.0;
        }
      }
    }
    data_scale += projected[i].norm() * norms;
  }

  // Equality multipliers: y minimises ||g + E'y||_2 (minimum-norm solution of
  // the least-squares problem E'y = -g; the complete orthogonal decomposition
  // determines the rank of E, which may be deficient, e.g. for M - M' = 0).
  const LinearEqualities eq = problem.EqualityRows();
  Eigen::VectorXd y = Eigen::VectorXd::Zero(eq.b.size());
  Eigen::VectorXd r = g;
  if (eq.b.size() > 0 && num_scalars > 0) {
    const Eigen::MatrixXd Et = Eigen::MatrixXd(eq.A).transpose();
    const Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(Et);
    y = cod.solve(-g);
    r = g + Et * y;
    for (int k = 0; k < num_scalars; ++k) {
      for (Eigen::Index j = 0; j < Et.cols(); ++j) {
        if (Et(k, j) != 0.0) {
          magnitude(k) += std::abs(Et(k, j) * y(j));
          terms(k) += 1.0;
        }
      }
    }
  }
  // The forward error of r computed in floating point (gamma_T sum |terms|,
  // gamma_T = T eps / (1 - T eps), T the products summed into r_k plus the
  // final addition): the computed ||r|| may be below the true one by up to
  // this, which matters once r is at rounding level (polished certificates,
  // lpv/lmi/certificate_polish.h).
  double residual_allowance_sq = 0.0;
  for (int k = 0; k < num_scalars; ++k) {
    const double t = terms(k) + 1.0;
    const double gamma = t * kEps / (1.0 - t * kEps);
    residual_allowance_sq += (gamma * magnitude(k)) * (gamma * magnitude(k));
  }
  result.residual_allowance = std::sqrt(residual_allowance_sq);
  const double c = c0 + eq.b.dot(y);

  // tau, the rounding allowance of c: each inner product <Z_i, M> of n_i^2
  // terms is computed with an error below about n_i^2 eps sum|Z||M| <=
  // n_i^2 eps ||Z_i||_F ||M||_F, and the projection and normalisation of Z
  // perturb it by a few eps ||Z_i||_F per unit of ||M||_F. c is built from
  // M = F_i0 - m_i I; the coefficient matrices F_ik enter through y (which
  // cancels the part of r they produce) and through the rounding of Z, so
  // their scale is included as well, and e'y adds eps sum_j |e_j| |y_j|.
  // The factor 1e3 covers the size-dependent constants for problems of
  // moderate size; a c above -tau is indistinguishable from 0 (or positive)
  // and proves nothing.
  result.rounding_allowance =
      kCertificateAllowanceFactor * kEps * (data_scale + eq.b.cwiseAbs().dot(y.cwiseAbs()));
  result.constant = c;
  result.residual = r;
  result.equality_multipliers = y;
  result.residual_norm = r.norm();
  const double residual_bound = result.residual_norm + result.residual_allowance;
  if (!(c < 0.0)) {
    result.certified_radius = 0.0;
  } else if (residual_bound == 0.0) {
    result.certified_radius = kInf;
  } else {
    result.certified_radius = -c / residual_bound;
  }
  if (!std::isfinite(c) || !std::isfinite(result.residual_norm)) {
    result.reason = "non-finite c or r";
  } else if (!(c < -result.rounding_allowance)) {
    result.reason = "c = " + Short(c) +
                    " is not below -tau = " + Short(-result.rounding_allowance) +
                    " (no contradiction)";
  } else if (!(result.certified_radius >= options.min_certified_radius)) {
    result.reason = "certified radius " + Short(result.certified_radius) +
                    " < min_certified_radius " + Short(options.min_certified_radius) +
                    " (||r|| = " + Short(result.residual_norm) + ")";
  } else {
    result.passed = true;
  }
  return result;
}

VerdictReport Verify(const LmiProblem& problem, const LmiSolution& solution,
                     const VerdictOptions& options) {
  ValidateOptions(options);
  VerdictReport report;
  report.solver_status = solution.status;  // for information only
  report.solver = solution.solver;
  std::vector<std::string> reasons;

  if (solution.x.size() == problem.num_scalars()) {
    report.feasibility_checked = true;
    report.feasibility = CheckFeasible(problem, solution.x, options);
    if (!report.feasibility.passed) {
      reasons.push_back("x is not strictly feasible: " + report.feasibility.reason);
    }
  } else if (solution.x.size() == 0) {
    reasons.push_back("no x");
  } else {
    reasons.push_back("x has " + std::to_string(solution.x.size()) + " entries, the problem " +
                      std::to_string(problem.num_scalars()) + " scalars");
  }

  if (!solution.lmi_duals.empty()) {
    const std::string malformed = CertificateInputProblem(problem, solution.lmi_duals);
    if (malformed.empty()) {
      report.certificate_checked = true;
      report.certificate = CheckInfeasibilityCertificate(problem, solution.lmi_duals, options);
      if (!report.certificate.passed) {
        reasons.push_back("LMI duals are no infeasibility certificate: " +
                          report.certificate.reason);
      }
    } else {
      reasons.push_back("malformed LMI duals: " + malformed);
    }
  } else {
    reasons.push_back("no LMI duals");
  }

  if (report.feasibility_checked && report.feasibility.passed) {
    report.verdict = Verdict::kFeasible;
    const FeasibilityCheck& f = report.feasibility;
    if (f.worst_lmi >= 0) {
      report.summary = "feasible: worst LMI slack " + Short(f.worst_slack) + " (lmi '" +
                       f.lmis[static_cast<std::size_t>(f.worst_lmi)].name + "')";
    } else {
      report.summary = "feasible: no LMI, equality residual " + Short(f.equality_residual);
    }
  } else if (report.certificate_checked && report.certificate.passed) {
    report.verdict = Verdict::kInfeasible;
    const CertificateCheck& cert = report.certificate;
    report.summary = "infeasible: certificate c = " + Short(cert.constant);
    if (std::isinf(cert.certified_radius)) {
      report.summary += ", excludes every x (r = 0)";
    } else if (cert.residual_norm == 0.0) {
      report.summary += ", excludes every x with ||x|| < " + Short(cert.certified_radius) +
                        " (r = 0 up to its rounding " + Short(cert.residual_allowance) + ")";
    } else {
      report.summary += ", excludes every x with ||x|| < " + Short(cert.certified_radius);
    }
  } else {
    report.verdict = Verdict::kUnknown;
    report.summary = "unknown: " + Join(reasons, "; ");
  }
  return report;
}

}  // namespace lpv
