// Scheduling parameters: range, nominal value, rate bound and design grid.
//
// A Parameter is one scalar scheduling variable rho_j with its admissible
// range [min, max] (§3 condition 3), its nominal value, the bound on its rate
// of variation drho_j/dt that the implementation guarantees (§6.2: the rate
// enters the parameter-dependent Lyapunov condition through its vertices) and
// an optional grid of design nodes (§4). A ParameterSet is the ordered list of
// the parameters of one model.
#ifndef LPV_MODEL_PARAMETER_H_
#define LPV_MODEL_PARAMETER_H_

#include <Eigen/Core>
#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "lpv/model/grid.h"
#include "lpv/model/signal.h"

namespace lpv {

/// Kind of bound on a parameter's rate of variation drho/dt.
enum class RateBoundKind {
  kUnbounded,  ///< Arbitrarily fast variation (the default).
  kZero,       ///< Time-invariant: drho/dt = 0.
  kSymmetric,  ///< |drho/dt| <= nu with nu > 0.
  kInterval,   ///< lo <= drho/dt <= hi with lo < hi, not symmetric about 0.
};

/// Bound on drho/dt, in the parameter's unit per second.
///
/// Factories normalise: Symmetric(0) and Interval(0, 0) are kZero, and
/// Interval(-nu, nu) is kSymmetric, so that two equal sets of admissible
/// rates compare equal.
class RateBound {
 public:
  /// Unbounded (the default).
  RateBound() = default;
  static RateBound Unbounded() { return RateBound(); }
  /// drho/dt = 0.
  static RateBound Zero();
  /// |drho/dt| <= nu. Throws InputError (source "rate bound") if nu is
  /// negative or not finite.
  static RateBound Symmetric(double nu);
  /// lo <= drho/dt <= hi. Throws InputError (source "rate bound") if lo or hi
  /// is not finite, lo > hi, or the interval excludes 0 (lo > 0 or hi < 0: a
  /// parameter whose rate stays there leaves any bounded range in finite
  /// time, so no schedule obeys the bound for all time).
  static RateBound Interval(double lo, double hi);

  RateBoundKind kind() const { return kind_; }
  /// False only for kUnbounded.
  bool bounded() const { return kind_ != RateBoundKind::kUnbounded; }
  /// Smallest admissible rate (-inf when unbounded).
  double lower() const { return lower_; }
  /// Largest admissible rate (+inf when unbounded).
  double upper() const { return upper_; }
  /// True when `rate` is admissible (lower() <= rate <= upper()); false for NaN.
  bool Contains(double rate) const { return rate >= lower_ && rate <= upper_; }
  /// Vertices of the admissible rate interval, increasing: {0} for kZero,
  /// {lo, hi} otherwise ({lo} when lo == hi). Throws InputError (source
  /// `what`) when unbounded, since an unbounded rate has no vertices.
  std::vector<double> Vertices(const std::string& what = "rate bound") const;
  /// Text form: "unbounded", "0", "|rate| <= 0.5", "[-1, 2]".
  std::string ToString() const;

  bool operator==(const RateBound& other) const;
  bool operator!=(const RateBound& other) const { return !(*this == other); }

 private:
  RateBound(RateBoundKind kind, double lower, double upper)
      : kind_(kind), lower_(lower), upper_(upper) {}
  RateBoundKind kind_ = RateBoundKind::kUnbounded;
  double lower_ = -std::numeric_limits<double>::infinity();
  double upper_ = std::numeric_limits<double>::infinity();
};

/// One scalar scheduling parameter. Immutable after construction.
class Parameter {
 public:
  /// Validates and builds a parameter.
  ///  - `name`: non-empty, no '*' (it joins monomials), no whitespace, not "1".
  ///  - `unit`: free text ("" when not given).
  ///  - `min` < `max`, both finite.
  ///  - `nominal`: inside [min, max]; default (nullopt) is (min + max) / 2.
  ///  - `grid`: empty (none given) or finite, strictly increasing, inside
  ///    [min, max].
  /// Throws InputError with source `source` and field `field` + ".min",
  /// ".nominal", ".grid[i]", ... naming the value.
  Parameter(std::string name, std::string unit, double min, double max,
            std::optional<double> nominal = std::nullopt, RateBound rate = RateBound(),
            std::vector<double> grid = {}, const std::string& source = "parameter",
            const std::string& field = "");

  const std::string& name() const { return name_; }
  const std::string& unit() const { return unit_; }
  double min() const { return min_; }
  double max() const { return max_; }
  double nominal() const { return nominal_; }
  const RateBound& rate() const { return rate_; }
  /// True when a grid was given; otherwise grid() is the default {min, max}.
  bool has_grid() const { return has_grid_; }
  /// Design grid: as given, or {min, max} when none was given.
  const std::vector<double>& grid() const { return grid_; }

  /// True when min <= rho <= max (false for NaN).
  bool Contains(double rho) const { return rho >= min_ && rho <= max_; }
  /// eta = (rho - min) / (max - min) (§3); 0 at min, 1 at max. Not clamped.
  double Normalize(double rho) const { return (rho - min_) / (max_ - min_); }
  /// Inverse of Normalize: rho = min + eta (max - min).
  double Denormalize(double eta) const { return min_ + eta * (max_ - min_); }
  /// Rate vertices (see RateBound::Vertices); throws InputError naming this
  /// parameter when its rate is unbounded.
  std::vector<double> RateVertices() const;

  /// All fields equal (exactly).
  bool operator==(const Parameter& other) const;
  bool operator!=(const Parameter& other) const { return !(*this == other); }

 private:
  std::string name_;
  std::string unit_;
  double min_ = 0.0;
  double max_ = 1.0;
  double nominal_ = 0.5;
  RateBound rate_;
  bool has_grid_ = false;
  std::vector<double> grid_;
};

/// Ordered list of parameters with unique names (possibly empty: an LTI
/// model). Vectors over the set (rho, eta, rates) have size() entries in this
/// order.
class ParameterSet {
 public:
  ParameterSet() = default;
  /// Throws InputError (source `source`, field "parameters[i].name") for a
  /// duplicate name.
  explicit ParameterSet(std::vector<Parameter> parameters,
                        const std::string& source = "parameter set");

  std::size_t size() const { return parameters_.size(); }
  bool empty() const { return parameters_.empty(); }
  const Parameter& operator[](std::size_t i) const { return parameters_[i]; }
  const std::vector<Parameter>& parameters() const { return parameters_; }
  /// The parameters' names, in order.
  std::vector<std::string> Names() const {
    std::vector<std::string> names;
    for (const Parameter& p : parameters_) names.push_back(p.name());
    return names;
  }
  /// Index of the parameter called `name`, or -1.
  int IndexOf(const std::string& name) const;
  /// The parameter called `name`; throws InputError (source "parameter set")
  /// naming it when absent.
  const Parameter& Get(const std::string& name) const;
  /// Names and units as a SignalList (for compatibility checks).
  SignalList AsSignals() const;

  /// The full design grid: one axis per parameter (name, unit, grid()).
  /// Throws InputError when the set is empty (a grid needs an axis).
  RectilinearGrid Grid() const;
  /// Nominal values (size() entries).
  Eigen::VectorXd Nominal() const;
  /// Lower and upper range bounds (size() entries each).
  Eigen::VectorXd Min() const;
  Eigen::VectorXd Max() const;
  /// True when rho has size() entries, each inside its range.
  bool Contains(const Eigen::VectorXd& rho) const;
  /// eta_j = (rho_j - min_j) / (max_j - min_j). Throws std::invalid_argument
  /// when rho.size() != size().
  Eigen::VectorXd Normalize(const Eigen::VectorXd& rho) const;
  /// Inverse of Normalize. Throws std::invalid_argument on a size mismatch.
  Eigen::VectorXd Denormalize(const Eigen::VectorXd& eta) const;
  /// Every combination of the parameters' rate vertices (Cartesian product,
  /// first parameter slowest); each vector has size() entries. One empty
  /// vector for an empty set. Throws InputError naming the first parameter
  /// whose rate is unbounded.
  std::vector<Eigen::VectorXd> RateVertices() const;

  bool operator==(const ParameterSet& other) const { return parameters_ == other.parameters_; }
  bool operator!=(const ParameterSet& other) const { return !(*this == other); }

 private:
  std::vector<Parameter> parameters_;
};

/// A copy of `parameters` in which parameter `only` (every parameter when
/// only < 0) has the rate bound |rho'| <= nu (nu == 0: time-invariant);
/// everything else unchanged. Throws InputError for nu negative or not
/// finite (RateBound::Symmetric).
ParameterSet WithSymmetricRate(const ParameterSet& parameters, int only, double nu);

}  // namespace lpv

#endif  // LPV_MODEL_PARAMETER_H_
