// Rectilinear, non-uniform N-dimensional grids.
//
// A grid is the Cartesian product of strictly increasing 1-D axes. Points are
// numbered row-major over the axes, first axis slowest (docs/formats.md
// "grid" matrices use the same order).
#ifndef LPV_MODEL_GRID_H_
#define LPV_MODEL_GRID_H_

#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace lpv {

/// One axis of a grid: the scheduling variable's name, unit and its strictly
/// increasing, finite breakpoints (at least one).
struct GridAxis {
  std::string name;
  std::string unit;
  std::vector<double> points;
};

/// Immutable rectilinear grid. Sizes: dims() axes, size() = prod(axis sizes)
/// points.
class RectilinearGrid {
 public:
  RectilinearGrid() = default;
  /// Throws InputError (source `what`) for no axes, an empty axis, a
  /// non-finite or non-increasing breakpoint, or a duplicate axis name.
  explicit RectilinearGrid(std::vector<GridAxis> axes, const std::string& what = "grid");

  std::size_t dims() const { return axes_.size(); }
  std::size_t size() const { return size_; }
  const GridAxis& axis(std::size_t i) const { return axes_[i]; }
  const std::vector<GridAxis>& axes() const { return axes_; }
  /// Number of points along axis i.
  std::size_t extent(std::size_t i) const { return axes_[i].points.size(); }
  /// Row-major stride of axis i (the last axis has stride 1).
  std::size_t stride(std::size_t i) const { return strides_[i]; }

  /// Flat index of the multi-index `index` (dims() entries, each < extent).
  std::size_t FlatIndex(const std::size_t* index) const;
  /// Multi-index of flat point `flat` written to `index` (dims() entries).
  void MultiIndex(std::size_t flat, std::size_t* index) const;
  /// Coordinates of flat point `flat` (dims() entries).
  Eigen::VectorXd Point(std::size_t flat) const;

  /// Same axes (names, units, breakpoints exactly).
  bool operator==(const RectilinearGrid& other) const;
  bool operator!=(const RectilinearGrid& other) const { return !(*this == other); }

 private:
  std::vector<GridAxis> axes_;
  std::vector<std::size_t> strides_;
  std::size_t size_ = 0;
};

}  // namespace lpv

#endif  // LPV_MODEL_GRID_H_
