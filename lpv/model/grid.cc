#include "lpv/model/grid.h"

#include <cmath>
#include <set>

#include "lpv/core/error.h"

namespace lpv {

RectilinearGrid::RectilinearGrid(std::vector<GridAxis> axes, const std::string& what)
    : axes_(std::move(axes)) {
  if (axes_.empty()) ThrowInputError(what, "axes", "a grid needs at least one axis");
  std::set<std::string> names;
  for (std::size_t a = 0; a < axes_.size(); ++a) {
    const GridAxis& axis = axes_[a];
    const std::string field = "axes[" + std::to_string(a) + "]";
    if (axis.name.empty()) ThrowInputError(what, field + ".name", "empty axis name");
    if (!names.insert(axis.name).second) {
      ThrowInputError(what, field + ".name", "duplicate axis name", "'" + axis.name + "'");
    }
    if (axis.points.empty()) ThrowInputError(what, field + ".points", "axis has no points");
    for (std::size_t i = 0; i < axis.points.size(); ++i) {
      const double p = axis.points[i];
      if (!std::isfinite(p)) {
        ThrowInputError(what, field + ".points[" + std::to_string(i) + "]",
                        "breakpoint is not finite", FormatNumber(p));
      }
      if (i > 0 && !(p > axis.points[i - 1])) {
        ThrowInputError(what, field + ".points[" + std::to_string(i) + "]",
                        "breakpoints must be strictly increasing",
                        FormatNumber(axis.points[i - 1]) + " then " + FormatNumber(p));
      }
    }
  }
  strides_.assign(axes_.size(), 1);
  size_ = 1;
  for (std::size_t a = axes_.size(); a-- > 0;) {
    strides_[a] = size_;
    size_ *= axes_[a].points.size();
  }
}

std::size_t RectilinearGrid::FlatIndex(const std::size_t* index) const {
  std::size_t flat = 0;
  for (std::size_t a = 0; a < axes_.size(); ++a) flat += index[a] * strides_[a];
  return flat;
}

void RectilinearGrid::MultiIndex(std::size_t flat, std::size_t* index) const {
  for (std::size_t a = 0; a < axes_.size(); ++a) {
    index[a] = flat / strides_[a];
    flat -= index[a] * strides_[a];
  }
}

Eigen::VectorXd RectilinearGrid::Point(std::size_t flat) const {
  Eigen::VectorXd p(static_cast<Eigen::Index>(axes_.size()));
  for (std::size_t a = 0; a < axes_.size(); ++a) {
    const std::size_t i = flat / strides_[a];
    flat -= i * strides_[a];
    p[static_cast<Eigen::Index>(a)] = axes_[a].points[i];
  }
  return p;
}

bool RectilinearGrid::operator==(const RectilinearGrid& other) const {
  if (axes_.size() != other.axes_.size()) return false;
  for (std::size_t a = 0; a < axes_.size(); ++a) {
    if (axes_[a].name != other.axes_[a].name || axes_[a].unit != other.axes_[a].unit ||
        axes_[a].points != other.axes_[a].points) {
      return false;
    }
  }
  return true;
}

}  // namespace lpv
