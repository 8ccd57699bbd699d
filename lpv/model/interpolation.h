// Multilinear interpolation on rectilinear, non-uniform N-dimensional grids.
//
// Real-time safe: Locate() and Weights() allocate nothing, throw nothing and
// run in bounded time (a binary search per axis, O(log n); 2^d corners).
// Exact at nodes, continuous across cell boundaries; out-of-range coordinates
// are clamped to the grid's box and flagged.
#ifndef LPV_MODEL_INTERPOLATION_H_
#define LPV_MODEL_INTERPOLATION_H_

#include <array>
#include <cstddef>
#include <cstdint>

#include "lpv/model/grid.h"

namespace lpv {

/// Largest number of scheduling dimensions the runtime supports (2^8 = 256
/// cell corners at most).
inline constexpr std::size_t kMaxScheduleDims = 8;
inline constexpr std::size_t kMaxCellCorners = std::size_t{1} << kMaxScheduleDims;

/// Where a point lies in the grid: per axis the lower breakpoint index of the
/// enclosing cell and the fraction alpha in [0, 1] across it (§5:
/// alpha = (rho - rho_i) / (rho_{i+1} - rho_i)). An axis with one breakpoint
/// has lower = 0, alpha = 0.
struct CellLocation {
  std::array<std::size_t, kMaxScheduleDims> lower{};
  std::array<double, kMaxScheduleDims> alpha{};
  /// Bit j set when coordinate j was below/above axis j's range (and clamped)
  /// or was NaN (then it is taken as the axis' lowest breakpoint).
  std::uint32_t clamped_mask = 0;
};

/// Cell corners of a location: flat grid indices and multilinear weights
/// (non-negative, summing to 1). `count` = 2^(number of axes with >1 point).
struct CornerWeights {
  std::array<std::size_t, kMaxCellCorners> index{};
  std::array<double, kMaxCellCorners> weight{};
  std::size_t count = 0;
};

/// Interpolation over a fixed grid. Construction copies the breakpoints; the
/// object is immutable afterwards and may be shared across threads.
class MultilinearInterpolator {
 public:
  /// Throws InputError if the grid has no axes (a default-constructed grid)
  /// or more than kMaxScheduleDims axes.
  explicit MultilinearInterpolator(const RectilinearGrid& grid);

  const RectilinearGrid& grid() const { return grid_; }

  /// Finds the enclosing cell of `rho` (grid().dims() coordinates). Returns
  /// true when any coordinate was clamped (on a one-point axis, any other
  /// value is out of range). A coordinate equal to an interior breakpoint
  /// starts the cell above it (alpha = 0); the top breakpoint gives the last
  /// cell with alpha = 1. noexcept, no allocation, O(log n) per axis.
  bool Locate(const double* rho, CellLocation* location) const noexcept;
  /// Corner indices and weights of a location. noexcept, no allocation.
  void Weights(const CellLocation& location, CornerWeights* corners) const noexcept;

  /// Convenience for offline use: interpolates `values` (one per grid point,
  /// row-major) at rho. Allocates nothing but is not meant for the RT path
  /// (about 4 KB of stack). In 1-D it computes (1 - alpha) v0 + alpha v1.
  double Interpolate(const double* values, const double* rho) const;

 private:
  RectilinearGrid grid_;
};

}  // namespace lpv

#endif  // LPV_MODEL_INTERPOLATION_H_
