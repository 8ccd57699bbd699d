#include "lpv/model/interpolation.h"

#include <cmath>
#include <string>
#include <vector>

#include "lpv/core/error.h"

namespace lpv {

MultilinearInterpolator::MultilinearInterpolator(const RectilinearGrid& grid) : grid_(grid) {
  if (grid_.dims() == 0) {
    ThrowInputError("interpolator", "grid", "grid has no axes");
  }
  if (grid_.dims() > kMaxScheduleDims) {
    ThrowInputError("interpolator", "grid",
                    "more scheduling dimensions than the runtime supports (at most " +
                        std::to_string(kMaxScheduleDims) + ")",
                    std::to_string(grid_.dims()));
  }
}

bool MultilinearInterpolator::Locate(const double* rho, CellLocation* location) const noexcept {
  location->clamped_mask = 0;
  const std::size_t dims = grid_.dims();
  for (std::size_t a = 0; a < dims; ++a) {
    const std::vector<double>& points = grid_.axis(a).points;
    const std::size_t n = points.size();
    const double lowest = points.front();
    const double highest = points.back();
    double value = rho[a];
    const std::uint32_t bit = std::uint32_t{1} << a;
    if (std::isnan(value)) {
      value = lowest;
      location->clamped_mask |= bit;
    } else if (value < lowest) {
      value = lowest;
      location->clamped_mask |= bit;
    } else if (value > highest) {
      value = highest;
      location->clamped_mask |= bit;
    }
    if (n == 1) {
      location->lower[a] = 0;
      location->alpha[a] = 0.0;
      continue;
    }
    // Branch-free binary search (ceil(log2 n) halvings, compiled to
    // conditional moves): the last breakpoint <= value, which exists because
    // value >= lowest. That is std::upper_bound - 1; value == highest gives
    // n - 1, folded into the last cell (alpha = 1).
    const double* first = points.data();
    std::size_t length = n;
    while (length > 1) {
      const std::size_t half = length / 2;
      first = first[half] <= value ? first + half : first;
      length -= half;
    }
    std::size_t lower = static_cast<std::size_t>(first - points.data());
    if (lower > n - 2) lower = n - 2;
    const double left = points[lower];
    const double right = points[lower + 1];
    // left <= value <= right, so rounding keeps alpha inside [0, 1].
    location->lower[a] = lower;
    location->alpha[a] = (value - left) / (right - left);
  }
  return location->clamped_mask != 0;
}

void MultilinearInterpolator::Weights(const CellLocation& location,
                                      CornerWeights* corners) const noexcept {
  // Axes with more than one breakpoint span the cell; singleton axes
  // contribute a factor 1 and no corner doubling.
  std::array<std::size_t, kMaxScheduleDims> active{};
  std::size_t n_active = 0;
  std::size_t base = 0;
  const std::size_t dims = grid_.dims();
  for (std::size_t a = 0; a < dims; ++a) {
    base += location.lower[a] * grid_.stride(a);
    if (grid_.extent(a) > 1) active[n_active++] = a;
  }
  const std::size_t count = std::size_t{1} << n_active;
  for (std::size_t c = 0; c < count; ++c) {
    std::size_t index = base;
    double weight = 1.0;
    for (std::size_t k = 0; k < n_active; ++k) {
      const std::size_t a = active[k];
      const double alpha = location.alpha[a];
      if ((c >> k) & 1u) {
        index += grid_.stride(a);
        weight *= alpha;
      } else {
        weight *= 1.0 - alpha;
      }
    }
    corners->index[c] = index;
    corners->weight[c] = weight;
  }
  corners->count = count;
}

double MultilinearInterpolator::Interpolate(const double* values, const double* rho) const {
  CellLocation location;
  Locate(rho, &location);
  CornerWeights corners;
  Weights(location, &corners);
  // Corner 0 first, so that in 1-D this is (1 - alpha) v0 + alpha v1, the
  // lesson's lerp, with the same rounding.
  double result = corners.weight[0] * values[corners.index[0]];
  for (std::size_t c = 1; c < corners.count; ++c) {
    result += corners.weight[c] * values[corners.index[c]];
  }
  return result;
}

}  // namespace lpv
