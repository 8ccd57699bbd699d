// Tabulated data that plant expressions call by name (lpv-plant/1, the
// aerodynamic tables of an aircraft): a function of 1 to 3 arguments given
// by its values on a rectilinear grid of breakpoints, interpolated
// multilinearly (linear between breakpoints along each axis, as Stevens &
// Lewis's and NASA TP-1538's tables are used).
//
// Cells and breakpoints. Along axis k with breakpoints b_0 < ... < b_{n-1}
// (n >= 2), x lies in cell i when b_i <= x < b_{i+1}; the last breakpoint
// belongs to the last cell. So at an interior breakpoint the value is
// continuous and a derivative is the one-sided derivative of the cell above
// (the right derivative), at b_{n-1} the left one: a documented choice, as
// the derivative of a piecewise-linear function jumps there.
//
// Extrapolation (past b_0 or b_{n-1}):
//  - kLinear: the end cell's multilinear formula continued (the book's rule:
//    the cell index is clamped to the end cells);
//  - kClamp: the argument is clamped to [b_0, b_{n-1}] (the value held, the
//    derivative along that axis 0 strictly outside).
//
// Derivatives: Partial gives any mixed partial of the interpolant inside a
// cell exactly (orders 0 or 1 per axis; an order >= 2 along one axis is 0,
// the interpolant being linear along each axis). Enclose gives an interval
// containing the value (or a partial) over a box of arguments, rounded
// outward. Immutable, cheap to share, safe from several threads.
#ifndef LPV_CORE_LOOKUP_TABLE_H_
#define LPV_CORE_LOOKUP_TABLE_H_

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "lpv/core/interval.h"

namespace lpv {

class LookupTable {
 public:
  enum class Extrapolation { kLinear, kClamp };
  static constexpr std::size_t kMaxDims = 3;
  /// Largest number of values of one table.
  static constexpr std::size_t kMaxValues = 1000000;

  /// `breakpoints`: one list per argument (1 to 3 arguments), each of at
  /// least 2 finite, strictly increasing numbers; `values`: the table in
  /// row-major order (the last argument varies fastest), prod(sizes)
  /// finite numbers. Throws InputError naming `source` and the field
  /// ("breakpoints[k]", "values") for anything else.
  LookupTable(std::string name, std::vector<std::vector<double>> breakpoints, std::vector<double> values,
              Extrapolation extrapolation, const std::string& source);

  const std::string& name() const { return name_; }
  std::size_t dims() const { return breakpoints_.size(); }
  const std::vector<double>& breakpoints(std::size_t k) const { return breakpoints_[k]; }
  const std::vector<double>& values() const { return values_; }
  Extrapolation extrapolation() const { return extrapolation_; }

  /// T(x) for x with dims() entries; NaN when an argument is NaN (and, with
  /// kLinear, +-inf arguments give non-finite values).
  double Evaluate(const double* x) const { return Partial(x, nullptr); }
  /// The partial derivative d^|o| T / prod_k dx_k^{o_k} at x (orders:
  /// dims() entries >= 0, or nullptr for the value), by the cell rule above.
  double Partial(const double* x, const int* orders) const;
  /// An interval containing Partial(y, orders) for every y in the box
  /// (dims() intervals); undefined when an interval is undefined, or
  /// unbounded where the table is not constant along it (kLinear).
  Interval Enclose(const Interval* box, const int* orders) const;

 private:
  // Value (or partial) of cell `cell` (one index per axis) at x, with the
  // sum of the magnitudes of its terms (for the rounding allowance).
  double CellFormula(const std::size_t* cell, const double* x, const int* orders, double* magnitude) const;

  std::string name_;
  std::vector<std::vector<double>> breakpoints_;
  std::vector<double> values_;
  std::vector<std::size_t> strides_;
  Extrapolation extrapolation_;
};

using LookupTablePtr = std::shared_ptr<const LookupTable>;

}  // namespace lpv

#endif  // LPV_CORE_LOOKUP_TABLE_H_
