#include "lpv/analysis/quadratic_stability.h"

#include <cmath>
#include <cstddef>
#include <set>
#include <utility>

#include "lpv/core/error.h"
#include "lpv/lmi/lmi_expression.h"
#include "lpv/model/grid.h"
#include "lpv/model/parameter.h"
#include "lpv/model/parameter_matrix.h"

namespace lpv {
namespace {

constexpr const char* kLmiSource = "quadratic stability LMI";

// "(name=value, ...)" over the given indices of `names` and `rho`.
std::string PointText(const std::vector<std::string>& names, const Eigen::VectorXd& rho,
                      const std::vector<std::size_t>& indices) {
  std::string text = "(";
  for (std::size_t k = 0; k < indices.size(); ++k) {
    const std::size_t j = indices[k];
    text += (k ? ", " : "") + names[j] + "=" + FormatNumber(rho[static_cast<Eigen::Index>(j)]);
  }
  return text + ")";
}

std::vector<std::string> ParameterNames(const ParameterSet& parameters) {
  return parameters.Names();
}

Eigen::VectorXd NominalOrEmpty(const ParameterSet& parameters) {
  return parameters.empty() ? Eigen::VectorXd() : parameters.Nominal();
}

FrozenPointSet PolynomialCorners(const LpvModel& model, const std::string& source) {
  const ParameterMatrix& a = model.a();
  const ParameterSet& parameters = model.parameters();
  const std::vector<std::string> names = ParameterNames(parameters);
  std::vector<bool> depends(a.n_parameters(), false);
  for (const PolynomialTerm& term : a.terms()) {
    if ((term.coefficient.array() == 0.0).all()) continue;  // contributes nothing
    for (std::size_t j = 0; j < term.exponents.size(); ++j) {
      if (term.exponents[j] >= 2) {
        ThrowInputError(source, "A.affine",
                        "the monomial '" + MonomialName(term.exponents, names) + "' has degree " +
                            std::to_string(term.exponents[j]) + " in '" + names[j] +
                            "'; a constant-P condition at finitely many points covers the whole "
                            "parameter set only when A has degree <= 1 in each parameter "
                            "(multi-affine); for higher degrees use `lpv certify --whole-set polya` "
                            "(Bernstein coefficient conditions) or its cell refinement");
      }
      if (term.exponents[j] == 1) depends[j] = true;
    }
  }
  std::vector<std::size_t> varying;
  for (std::size_t j = 0; j < depends.size(); ++j) {
    if (depends[j]) varying.push_back(j);
  }
  if (varying.size() > static_cast<std::size_t>(kMaxCornerParameters)) {
    ThrowInputError(source, "A.affine",
                    "A depends on more than " + std::to_string(kMaxCornerParameters) +
                        " parameters: too many corners of the parameter box",
                    std::to_string(varying.size()) + " parameters");
  }
  FrozenPointSet set;
  set.guarantee = PointGuarantee::kWholeSet;
  const Eigen::VectorXd nominal = NominalOrEmpty(parameters);
  if (varying.empty()) {
    set.points.push_back({"constant", nominal, a.Evaluate(nominal)});
    return set;
  }
  const std::size_t k = varying.size();
  const std::size_t count = std::size_t{1} << k;
  set.points.reserve(count);
  for (std::size_t mask = 0; mask < count; ++mask) {
    Eigen::VectorXd rho = nominal;
    for (std::size_t v = 0; v < k; ++v) {
      // First varying parameter slowest: it takes the most significant bit.
      const bool upper = ((mask >> (k - 1 - v)) & 1u) != 0;
      const Parameter& p = parameters[varying[v]];
      rho[static_cast<Eigen::Index>(varying[v])] = upper ? p.max() : p.min();
    }
    set.points.push_back({"corner " + PointText(names, rho, varying), rho, a.Evaluate(rho)});
  }
  return set;
}

FrozenPointSet GridPoints(const LpvModel& model) {
  const ParameterMatrix& a = model.a();
  const RectilinearGrid& grid = a.grid();
  std::vector<std::string> names;
  std::vector<std::size_t> all;
  for (std::size_t i = 0; i < grid.dims(); ++i) {
    names.push_back(grid.axis(i).name);
    all.push_back(i);
  }
  FrozenPointSet set;
  set.guarantee = PointGuarantee::kGridPointsOnly;
  set.points.reserve(grid.size());
  for (std::size_t flat = 0; flat < grid.size(); ++flat) {
    const Eigen::VectorXd rho = grid.Point(flat);
    set.points.push_back({"grid " + PointText(names, rho, all), rho, a.matrices()[flat]});
  }
  return set;
}

void CheckOptions(const QuadraticStabilityOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) ThrowInputError(kLmiSource, "options", error);
}

}  // namespace

const char* PointGuaranteeName(PointGuarantee guarantee) {
  switch (guarantee) {
    case PointGuarantee::kWholeSet:
      return "whole-set";
    case PointGuarantee::kGridPointsOnly:
      return "grid-points-only";
  }
  return "unknown";
}

FrozenPointSet ConstantLyapunovPoints(const LpvModel& model, const std::string& source) {
  const std::string where = source.empty() ? "LPV model '" + model.name() + "'" : source;
  const ParameterMatrix& a = model.a();
  switch (a.form()) {
    case ParameterMatrix::Form::kConstant: {
      FrozenPointSet set;
      set.guarantee = PointGuarantee::kWholeSet;
      set.points.push_back({"constant", NominalOrEmpty(model.parameters()), a.matrices().front()});
      return set;
    }
    case ParameterMatrix::Form::kPolytopic: {
      FrozenPointSet set;
      set.guarantee = PointGuarantee::kWholeSet;
      const std::size_t n = a.n_vertices();
      set.points.reserve(n);
      for (std::size_t i = 0; i < n; ++i) {
        set.points.push_back(
            {"vertex " + std::to_string(i + 1),
             Eigen::VectorXd::Unit(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(i)),
             a.matrices()[i]});
      }
      return set;
    }
    case ParameterMatrix::Form::kPolynomial:
      return PolynomialCorners(model, where);
    case ParameterMatrix::Form::kGridded:
      return GridPoints(model);
  }
  ThrowInputError(where, "A", "unknown matrix form");
}

bool QuadraticStabilityOptions::IsValid(std::string* error) const {
  std::string message;
  if (!std::isfinite(decay_rate) || decay_rate < 0.0) {
    message = "decay_rate: must be finite and >= 0 (1/s) (got " + FormatNumber(decay_rate) + ")";
  } else if (!std::isfinite(condition_bound) || !(condition_bound > 1.0)) {
    message = "condition_bound: must be finite and > 1 (got " + FormatNumber(condition_bound) + ")";
  }
  if (message.empty()) return true;
  if (error != nullptr) *error = message;
  return false;
}

QuadraticStabilityLmi BuildQuadraticStabilityLmi(const std::vector<Eigen::MatrixXd>& A,
                                                 const std::vector<std::string>& names,
                                                 const QuadraticStabilityOptions& options) {
  CheckOptions(options);
  if (A.empty()) ThrowInputError(kLmiSource, "A", "no points (at least one matrix is needed)");
  if (names.size() != A.size()) {
    ThrowInputError(kLmiSource, "names",
                    "one name per matrix is needed (" + std::to_string(A.size()) + " matrices)",
                    std::to_string(names.size()) + " names");
  }
  const Eigen::Index n = A.front().rows();
  std::set<std::string> seen;
  for (std::size_t i = 0; i < A.size(); ++i) {
    const std::string field = "A[" + std::to_string(i) + "] (" + names[i] + ")";
    const Eigen::MatrixXd& Ai = A[i];
    if (Ai.rows() == 0 || Ai.rows() != Ai.cols()) {
      ThrowInputError(kLmiSource, field, "must be square and non-empty",
                      std::to_string(Ai.rows()) + "x" + std::to_string(Ai.cols()));
    }
    if (Ai.rows() != n) {
      ThrowInputError(kLmiSource, field,
                      "must have the size of A[0], " + std::to_string(n) + "x" + std::to_string(n),
                      std::to_string(Ai.rows()) + "x" + std::to_string(Ai.cols()));
    }
    if (!Ai.allFinite()) ThrowInputError(kLmiSource, field, "has a NaN or infinite entry");
    if (!seen.insert(names[i]).second) {
      ThrowInputError(kLmiSource, "names[" + std::to_string(i) + "]", "duplicate point name",
                      "'" + names[i] + "'");
    }
  }

  const int size = static_cast<int>(n);
  const double alpha = options.decay_rate;
  const double kappa = options.condition_bound;
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  const Eigen::MatrixXd one = Eigen::MatrixXd::Ones(1, 1);

  QuadraticStabilityLmi lmi;
  LmiProblem& problem = lmi.problem;
  lmi.P = problem.AddSymmetric("P", size);
  lmi.t = problem.AddScalar("t");
  const LmiExpression P = problem.Var(lmi.P);
  problem.AddLmi("P >= I", P - LmiExpression::Constant(I));
  problem.AddLmi("P <= kappa I", LmiExpression::Constant(kappa * I) - P);
  for (std::size_t i = 0; i < A.size(); ++i) {
    // A'P + PA + 2 alpha P = (A + alpha I)'P + P(A + alpha I).
    const Eigen::MatrixXd shifted = A[i] + alpha * I;
    // One condition per point: solvers may treat them lazily (constraint
    // generation) and still answer for the whole set of points.
    problem.AddLmi("lyapunov at " + names[i],
                   -(shifted.transpose() * P + P * shifted) - problem.Scaled(lmi.t, I), 0.0,
                   LmiRole::kSampled);
  }
  problem.AddLmi("t <= 1", LmiExpression::Constant(one) - problem.Scaled(lmi.t, one));
  problem.SetObjective(-problem.TraceFunctional(lmi.t, one));
  lmi.point_names = names;
  return lmi;
}

QuadraticStabilityLmi BuildQuadraticStabilityLmi(const FrozenPointSet& points,
                                                 const QuadraticStabilityOptions& options) {
  std::vector<Eigen::MatrixXd> A;
  std::vector<std::string> names;
  A.reserve(points.points.size());
  names.reserve(points.points.size());
  for (const FrozenPoint& point : points.points) {
    A.push_back(point.A);
    names.push_back(point.name);
  }
  return BuildQuadraticStabilityLmi(A, names, options);
}

}  // namespace lpv
