#include "lpv/core/lookup_table.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include "lpv/core/error.h"

namespace lpv {

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

// The cell of x along breakpoints b (b_i <= x < b_{i+1}; the last
// breakpoint and beyond in the last cell, below b_0 in the first).
std::size_t CellOf(const std::vector<double>& b, double x) {
  const auto it = std::upper_bound(b.begin(), b.end(), x);
  const std::size_t above = static_cast<std::size_t>(it - b.begin());
  if (above == 0) return 0;
  return std::min(above - 1, b.size() - 2);
}

// One piece of an argument interval: inside cell `cell` over [lo, hi]; a
// held piece is a clamped region outside the breakpoints (the argument
// fixed at lo = hi, the derivative along the axis zero).
struct Piece {
  std::size_t cell = 0;
  double lo = 0.0;
  double hi = 0.0;
  bool held = false;
};

}  // namespace

LookupTable::LookupTable(std::string name, std::vector<std::vector<double>> breakpoints, std::vector<double> values,
                         Extrapolation extrapolation, const std::string& source)
    : name_(std::move(name)),
      breakpoints_(std::move(breakpoints)),
      values_(std::move(values)),
      extrapolation_(extrapolation) {
  if (breakpoints_.empty() || breakpoints_.size() > kMaxDims) {
    ThrowInputError(source, "breakpoints", "a table has 1 to 3 arguments (one breakpoint list each)",
                    std::to_string(breakpoints_.size()) + " lists");
  }
  std::size_t size = 1;
  for (std::size_t k = 0; k < breakpoints_.size(); ++k) {
    const std::vector<double>& b = breakpoints_[k];
    const std::string field = "breakpoints[" + std::to_string(k) + "]";
    if (b.size() < 2) ThrowInputError(source, field, "needs at least 2 breakpoints", std::to_string(b.size()));
    for (std::size_t i = 0; i < b.size(); ++i) {
      if (!std::isfinite(b[i])) ThrowInputError(source, field + "[" + std::to_string(i) + "]", "must be finite");
      if (i > 0 && !(b[i] > b[i - 1])) {
        ThrowInputError(source, field + "[" + std::to_string(i) + "]",
                        "breakpoints must be strictly increasing (after " + FormatNumber(b[i - 1]) + ")",
                        FormatNumber(b[i]));
      }
    }
    if (size > kMaxValues / b.size()) {
      ThrowInputError(source, "values", "more than " + std::to_string(kMaxValues) + " values");
    }
    size *= b.size();
  }
  if (values_.size() != size) {
    std::string shape;
    for (const std::vector<double>& b : breakpoints_) shape += (shape.empty() ? "" : " x ") + std::to_string(b.size());
    ThrowInputError(source, "values", "must have " + std::to_string(size) + " entries (" + shape + " breakpoints)",
                    std::to_string(values_.size()) + " entries");
  }
  for (std::size_t i = 0; i < values_.size(); ++i) {
    if (!std::isfinite(values_[i])) ThrowInputError(source, "values[" + std::to_string(i) + "]", "must be finite");
  }
  strides_.assign(breakpoints_.size(), 1);
  for (std::size_t k = breakpoints_.size() - 1; k > 0; --k) {
    strides_[k - 1] = strides_[k] * breakpoints_[k].size();
  }
}

double LookupTable::CellFormula(const std::size_t* cell, const double* x, const int* orders, double* magnitude) const {
  const std::size_t d = dims();
  double w0[kMaxDims], w1[kMaxDims];
  std::size_t base = 0;
  for (std::size_t k = 0; k < d; ++k) {
    const std::vector<double>& b = breakpoints_[k];
    const double lo = b[cell[k]], hi = b[cell[k] + 1], h = hi - lo;
    if (orders != nullptr && orders[k] == 1) {
      w0[k] = -1.0 / h;
      w1[k] = 1.0 / h;
    } else {
      w0[k] = (hi - x[k]) / h;
      w1[k] = (x[k] - lo) / h;
    }
    base += cell[k] * strides_[k];
  }
  double sum = 0.0, abs_sum = 0.0;
  for (std::size_t corner = 0; corner < (std::size_t{1} << d); ++corner) {
    double w = 1.0;
    std::size_t index = base;
    for (std::size_t k = 0; k < d; ++k) {
      const bool up = (corner >> k) & 1u;
      w *= up ? w1[k] : w0[k];
      if (up) index += strides_[k];
    }
    const double term = w * values_[index];
    sum += term;
    abs_sum += std::abs(term);
  }
  if (magnitude != nullptr) *magnitude = abs_sum;
  return sum;
}

double LookupTable::Partial(const double* x, const int* orders) const {
  const std::size_t d = dims();
  double at[kMaxDims];
  std::size_t cell[kMaxDims];
  for (std::size_t k = 0; k < d; ++k) {
    const int order = orders == nullptr ? 0 : orders[k];
    if (order >= 2) return 0.0;
    if (std::isnan(x[k])) return std::numeric_limits<double>::quiet_NaN();
    const std::vector<double>& b = breakpoints_[k];
    at[k] = x[k];
    if (extrapolation_ == Extrapolation::kClamp && (x[k] < b.front() || x[k] > b.back())) {
      if (order == 1) return 0.0;
      at[k] = std::clamp(x[k], b.front(), b.back());
    }
    cell[k] = CellOf(b, at[k]);
  }
  return CellFormula(cell, at, orders, nullptr);
}

Interval LookupTable::Enclose(const Interval* box, const int* orders) const {
  const std::size_t d = dims();
  std::vector<Piece> pieces[kMaxDims];
  bool zero_possible = false;  // a held piece along an axis differentiated
  for (std::size_t k = 0; k < d; ++k) {
    const int order = orders == nullptr ? 0 : orders[k];
    if (order >= 2) return Interval::Point(0.0);
    if (!box[k].defined()) return Interval::Undefined();
    const std::vector<double>& b = breakpoints_[k];
    double lo = box[k].lo, hi = box[k].hi;
    if (extrapolation_ == Extrapolation::kClamp) {
      if (lo < b.front()) {
        if (order == 1) {
          zero_possible = true;
        } else {
          pieces[k].push_back({0, b.front(), b.front(), true});
        }
      }
      if (hi > b.back()) {
        if (order == 1) {
          zero_possible = true;
        } else {
          pieces[k].push_back({b.size() - 2, b.back(), b.back(), true});
        }
      }
      lo = std::max(lo, b.front());
      hi = std::min(hi, b.back());
      if (lo > hi) continue;  // wholly outside: only held pieces
    } else if (!std::isfinite(lo) || !std::isfinite(hi)) {
      return Interval::Undefined();
    }
    const std::size_t first = CellOf(b, lo), last = CellOf(b, hi);
    for (std::size_t i = first; i <= last; ++i) {
      const double cell_lo = i == first ? lo : b[i];
      const double cell_hi = i == last ? hi : b[i + 1];
      pieces[k].push_back({i, cell_lo, cell_hi, false});
    }
  }
  double min = std::numeric_limits<double>::infinity(), max = -min, magnitude = 0.0;
  if (zero_possible) min = max = 0.0;
  std::size_t choice[kMaxDims] = {0, 0, 0};
  bool empty = false;
  for (std::size_t k = 0; k < d; ++k) empty = empty || pieces[k].empty();
  while (!empty) {
    // The corners of the chosen pieces' box (inside one cell the formula is
    // multilinear, so its extremes over the box are at corners).
    std::size_t cell[kMaxDims];
    for (std::size_t k = 0; k < d; ++k) cell[k] = pieces[k][choice[k]].cell;
    for (std::size_t corner = 0; corner < (std::size_t{1} << d); ++corner) {
      double x[kMaxDims];
      for (std::size_t k = 0; k < d; ++k) {
        const Piece& p = pieces[k][choice[k]];
        x[k] = ((corner >> k) & 1u) ? p.hi : p.lo;
      }
      double m = 0.0;
      const double v = CellFormula(cell, x, orders, &m);
      min = std::min(min, v);
      max = std::max(max, v);
      magnitude = std::max(magnitude, m);
    }
    std::size_t k = 0;
    for (; k < d; ++k) {
      if (++choice[k] < pieces[k].size()) break;
      choice[k] = 0;
    }
    if (k == d) break;
  }
  if (!std::isfinite(min) || !std::isfinite(max)) return Interval::Undefined();
  // Rounding of the corner formula: 2^d products of d + 1 rounded factors
  // summed, each factor within a few units of its exact value.
  const double allowance = 8.0 * static_cast<double>(d + 2) * kEps * magnitude + std::numeric_limits<double>::min();
  return Interval::Of(min - allowance, max + allowance);
}

}  // namespace lpv
