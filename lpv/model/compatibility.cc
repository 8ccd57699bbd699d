#include "lpv/model/compatibility.h"

#include <vector>

#include "lpv/core/error.h"
#include "lpv/model/signal.h"

namespace lpv {

void CheckParametersCompatible(const ParameterSet& a, const std::string& a_source,
                               const ParameterSet& b, const std::string& b_source) {
  CheckCompatible(a.AsSignals(), a_source, b.AsSignals(), b_source, "parameters");
}

void CheckGridWithinParameters(const RectilinearGrid& grid, const std::string& grid_source,
                               const ParameterSet& parameters,
                               const std::string& parameters_source) {
  std::vector<Signal> axes;
  axes.reserve(grid.dims());
  for (const GridAxis& axis : grid.axes()) axes.push_back({axis.name, axis.unit});
  CheckCompatible(SignalList(axes, grid_source), grid_source, parameters.AsSignals(),
                  parameters_source, "grid axes");
  for (std::size_t i = 0; i < grid.dims(); ++i) {
    const Parameter& p = parameters[i];
    const std::vector<double>& points = grid.axis(i).points;
    for (std::size_t k = 0; k < points.size(); ++k) {
      if (!p.Contains(points[k])) {
        ThrowInputError(grid_source + " vs " + parameters_source,
                        "grid.axes[" + std::to_string(i) + "].points[" + std::to_string(k) + "]",
                        "grid point outside the range [" + FormatNumber(p.min()) + ", " +
                            FormatNumber(p.max()) + "] of parameter '" + p.name() + "'",
                        FormatNumber(points[k]));
      }
    }
  }
}

void CheckModelsCompatible(const LpvModel& a, const std::string& a_source, const LpvModel& b,
                           const std::string& b_source) {
  const std::string both = a_source + " vs " + b_source;
  const auto kind = [](const LpvModel& m) {
    return m.scheduling() == LpvModel::Scheduling::kSimplex ? std::string("polytopic (simplex)")
                                                            : std::string("parameter-scheduled");
  };
  if (a.scheduling() != b.scheduling()) {
    ThrowInputError(both, "scheduling", "models are scheduled differently",
                    kind(a) + " vs " + kind(b));
  }
  if (a.scheduling() == LpvModel::Scheduling::kSimplex) {
    if (a.n_vertices() != b.n_vertices()) {
      ThrowInputError(both, "vertices", "polytopes have different vertex counts",
                      std::to_string(a.n_vertices()) + " vs " + std::to_string(b.n_vertices()));
    }
  } else {
    CheckParametersCompatible(a.parameters(), a_source, b.parameters(), b_source);
  }
  CheckCompatible(a.states(), a_source, b.states(), b_source, "states");
  CheckCompatible(a.disturbances(), a_source, b.disturbances(), b_source, "disturbances");
  CheckCompatible(a.inputs(), a_source, b.inputs(), b_source, "inputs");
  CheckCompatible(a.outputs(), a_source, b.outputs(), b_source, "outputs");
}

}  // namespace lpv
