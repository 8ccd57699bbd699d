#include "lpv/model/parameter.h"

#include <cmath>
#include <set>
#include <stdexcept>
#include <utility>

#include "lpv/core/error.h"

namespace lpv {

RateBound RateBound::Zero() { return RateBound(RateBoundKind::kZero, 0.0, 0.0); }

RateBound RateBound::Symmetric(double nu) {
  if (!std::isfinite(nu))
    ThrowInputError("rate bound", "nu", "rate bound is not finite", FormatNumber(nu));
  if (nu < 0.0) ThrowInputError("rate bound", "nu", "negative rate bound", FormatNumber(nu));
  if (nu == 0.0) return Zero();
  return RateBound(RateBoundKind::kSymmetric, -nu, nu);
}

RateBound RateBound::Interval(double lo, double hi) {
  if (!std::isfinite(lo))
    ThrowInputError("rate bound", "lo", "rate bound is not finite", FormatNumber(lo));
  if (!std::isfinite(hi))
    ThrowInputError("rate bound", "hi", "rate bound is not finite", FormatNumber(hi));
  if (lo > hi) {
    ThrowInputError("rate bound", "[lo, hi]", "rate interval needs lo <= hi",
                    "[" + FormatNumber(lo) + ", " + FormatNumber(hi) + "]");
  }
  if (lo > 0.0 || hi < 0.0) {
    ThrowInputError("rate bound", "[lo, hi]",
                    "a rate interval must contain 0: a parameter whose rate stays in it leaves any bounded range, "
                    "so no schedule obeys it for all time (one that only increases has [0, hi])",
                    "[" + FormatNumber(lo) + ", " + FormatNumber(hi) + "]");
  }
  if (lo == 0.0 && hi == 0.0) return Zero();
  if (lo == -hi) return RateBound(RateBoundKind::kSymmetric, lo, hi);
  return RateBound(RateBoundKind::kInterval, lo, hi);
}

std::vector<double> RateBound::Vertices(const std::string& what) const {
  switch (kind_) {
    case RateBoundKind::kUnbounded:
      ThrowInputError(what, "rate", "an unbounded rate has no vertices; give a rate bound",
                      "unbounded");
    case RateBoundKind::kZero:
      return {0.0};
    case RateBoundKind::kSymmetric:
    case RateBoundKind::kInterval:
      break;
  }
  if (lower_ == upper_) return {lower_};
  return {lower_, upper_};
}

std::string RateBound::ToString() const {
  switch (kind_) {
    case RateBoundKind::kUnbounded:
      return "unbounded";
    case RateBoundKind::kZero:
      return "0";
    case RateBoundKind::kSymmetric:
      return "|rate| <= " + FormatNumber(upper_);
    case RateBoundKind::kInterval:
      break;
  }
  return "[" + FormatNumber(lower_) + ", " + FormatNumber(upper_) + "]";
}

bool RateBound::operator==(const RateBound& other) const {
  return kind_ == other.kind_ && lower_ == other.lower_ && upper_ == other.upper_;
}

namespace {

std::string Join(const std::string& field, const std::string& member) {
  return field.empty() ? member : field + "." + member;
}

std::string RangeText(double min, double max) {
  return "[" + FormatNumber(min) + ", " + FormatNumber(max) + "]";
}

}  // namespace

Parameter::Parameter(std::string name, std::string unit, double min, double max,
                     std::optional<double> nominal, RateBound rate, std::vector<double> grid,
                     const std::string& source, const std::string& field)
    : name_(std::move(name)), unit_(std::move(unit)), min_(min), max_(max), rate_(rate) {
  if (name_.empty()) ThrowInputError(source, Join(field, "name"), "empty parameter name");
  if (name_ == "1" || name_.find_first_of("* \t\r\n") != std::string::npos) {
    ThrowInputError(source, Join(field, "name"),
                    "parameter name must not be \"1\" nor contain '*' or whitespace "
                    "(they are monomial syntax)",
                    "'" + name_ + "'");
  }
  if (!std::isfinite(min_)) {
    ThrowInputError(source, Join(field, "min"), "min is not finite", FormatNumber(min_));
  }
  if (!std::isfinite(max_)) {
    ThrowInputError(source, Join(field, "max"), "max is not finite", FormatNumber(max_));
  }
  if (!(min_ < max_)) {
    ThrowInputError(source, Join(field, "max"), "need min < max",
                    "min " + FormatNumber(min_) + ", max " + FormatNumber(max_));
  }
  nominal_ = nominal.has_value() ? *nominal : 0.5 * (min_ + max_);
  if (!std::isfinite(nominal_)) {
    ThrowInputError(source, Join(field, "nominal"), "nominal is not finite",
                    FormatNumber(nominal_));
  }
  if (!Contains(nominal_)) {
    ThrowInputError(source, Join(field, "nominal"),
                    "nominal value outside the range " + RangeText(min_, max_),
                    FormatNumber(nominal_));
  }
  has_grid_ = !grid.empty();
  for (std::size_t i = 0; i < grid.size(); ++i) {
    const std::string at = Join(field, "grid[" + std::to_string(i) + "]");
    if (!std::isfinite(grid[i]))
      ThrowInputError(source, at, "grid point is not finite", FormatNumber(grid[i]));
    if (!Contains(grid[i])) {
      ThrowInputError(source, at, "grid point outside the range " + RangeText(min_, max_),
                      FormatNumber(grid[i]));
    }
    if (i > 0 && !(grid[i] > grid[i - 1])) {
      ThrowInputError(source, at, "grid must be strictly increasing",
                      FormatNumber(grid[i - 1]) + " then " + FormatNumber(grid[i]));
    }
  }
  grid_ = has_grid_ ? std::move(grid) : std::vector<double>{min_, max_};
}

std::vector<double> Parameter::RateVertices() const {
  return rate_.Vertices("parameter '" + name_ + "'");
}

bool Parameter::operator==(const Parameter& other) const {
  return name_ == other.name_ && unit_ == other.unit_ && min_ == other.min_ && max_ == other.max_ &&
         nominal_ == other.nominal_ && rate_ == other.rate_ && has_grid_ == other.has_grid_ &&
         grid_ == other.grid_;
}

ParameterSet::ParameterSet(std::vector<Parameter> parameters, const std::string& source)
    : parameters_(std::move(parameters)) {
  std::set<std::string> names;
  for (std::size_t i = 0; i < parameters_.size(); ++i) {
    if (!names.insert(parameters_[i].name()).second) {
      ThrowInputError(source, "parameters[" + std::to_string(i) + "].name",
                      "duplicate parameter name", "'" + parameters_[i].name() + "'");
    }
  }
}

int ParameterSet::IndexOf(const std::string& name) const {
  for (std::size_t i = 0; i < parameters_.size(); ++i) {
    if (parameters_[i].name() == name) return static_cast<int>(i);
  }
  return -1;
}

const Parameter& ParameterSet::Get(const std::string& name) const {
  const int i = IndexOf(name);
  if (i < 0)
    ThrowInputError("parameter set", "parameters", "no parameter of this name", "'" + name + "'");
  return parameters_[static_cast<std::size_t>(i)];
}

SignalList ParameterSet::AsSignals() const {
  std::vector<Signal> signals;
  signals.reserve(parameters_.size());
  for (const Parameter& p : parameters_) signals.push_back({p.name(), p.unit()});
  return SignalList(std::move(signals), "parameters");
}

RectilinearGrid ParameterSet::Grid() const {
  std::vector<GridAxis> axes;
  axes.reserve(parameters_.size());
  for (const Parameter& p : parameters_) axes.push_back({p.name(), p.unit(), p.grid()});
  return RectilinearGrid(std::move(axes), "parameter grid");
}

Eigen::VectorXd ParameterSet::Nominal() const {
  Eigen::VectorXd v(static_cast<Eigen::Index>(size()));
  for (std::size_t i = 0; i < size(); ++i)
    v[static_cast<Eigen::Index>(i)] = parameters_[i].nominal();
  return v;
}

Eigen::VectorXd ParameterSet::Min() const {
  Eigen::VectorXd v(static_cast<Eigen::Index>(size()));
  for (std::size_t i = 0; i < size(); ++i) v[static_cast<Eigen::Index>(i)] = parameters_[i].min();
  return v;
}

Eigen::VectorXd ParameterSet::Max() const {
  Eigen::VectorXd v(static_cast<Eigen::Index>(size()));
  for (std::size_t i = 0; i < size(); ++i) v[static_cast<Eigen::Index>(i)] = parameters_[i].max();
  return v;
}

bool ParameterSet::Contains(const Eigen::VectorXd& rho) const {
  if (static_cast<std::size_t>(rho.size()) != size()) return false;
  for (std::size_t i = 0; i < size(); ++i) {
    if (!parameters_[i].Contains(rho[static_cast<Eigen::Index>(i)])) return false;
  }
  return true;
}

namespace {
void CheckSize(const Eigen::VectorXd& v, std::size_t n, const char* what) {
  if (static_cast<std::size_t>(v.size()) != n) {
    throw std::invalid_argument(std::string(what) + ": vector has " + std::to_string(v.size()) +
                                " entries, the parameter set has " + std::to_string(n));
  }
}
}  // namespace

Eigen::VectorXd ParameterSet::Normalize(const Eigen::VectorXd& rho) const {
  CheckSize(rho, size(), "ParameterSet::Normalize");
  Eigen::VectorXd eta(rho.size());
  for (Eigen::Index i = 0; i < rho.size(); ++i) {
    eta[i] = parameters_[static_cast<std::size_t>(i)].Normalize(rho[i]);
  }
  return eta;
}

Eigen::VectorXd ParameterSet::Denormalize(const Eigen::VectorXd& eta) const {
  CheckSize(eta, size(), "ParameterSet::Denormalize");
  Eigen::VectorXd rho(eta.size());
  for (Eigen::Index i = 0; i < eta.size(); ++i) {
    rho[i] = parameters_[static_cast<std::size_t>(i)].Denormalize(eta[i]);
  }
  return rho;
}

std::vector<Eigen::VectorXd> ParameterSet::RateVertices() const {
  std::vector<std::vector<double>> per_parameter;
  per_parameter.reserve(size());
  for (const Parameter& p : parameters_) per_parameter.push_back(p.RateVertices());
  std::vector<Eigen::VectorXd> result(1, Eigen::VectorXd(static_cast<Eigen::Index>(size())));
  for (std::size_t j = 0; j < size(); ++j) {
    std::vector<Eigen::VectorXd> next;
    next.reserve(result.size() * per_parameter[j].size());
    for (const Eigen::VectorXd& partial : result) {
      for (double v : per_parameter[j]) {
        next.push_back(partial);
        next.back()[static_cast<Eigen::Index>(j)] = v;
      }
    }
    result = std::move(next);
  }
  return result;
}

ParameterSet WithSymmetricRate(const ParameterSet& parameters, int only, double nu) {
  std::vector<Parameter> list;
  for (std::size_t j = 0; j < parameters.size(); ++j) {
    const Parameter& p = parameters[j];
    const bool change = only < 0 || static_cast<std::size_t>(only) == j;
    const RateBound rate = !change ? p.rate() : (nu == 0.0 ? RateBound::Zero() : RateBound::Symmetric(nu));
    list.emplace_back(p.name(), p.unit(), p.min(), p.max(), p.nominal(), rate,
                      p.has_grid() ? p.grid() : std::vector<double>{});
  }
  return ParameterSet(std::move(list));
}

}  // namespace lpv
