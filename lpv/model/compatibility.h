// Coordinate compatibility of models, parameter sets and grids (§2, §5.2).
//
// Interpolating or combining objects expressed in different coordinates
// (another state order, a renamed input, other units, parameters in another
// order) yields a smooth but physically meaningless result. These checks
// reject such combinations with an InputError naming the first mismatch and
// both values; the message source is "<a_source> vs <b_source>".
#ifndef LPV_MODEL_COMPATIBILITY_H_
#define LPV_MODEL_COMPATIBILITY_H_

#include <string>

#include "lpv/model/grid.h"
#include "lpv/model/lpv_model.h"
#include "lpv/model/parameter.h"

namespace lpv {

/// Throws InputError unless `a` and `b` have the same number of parameters
/// with the same names and units in the same order (field "parameters[i]").
/// Ranges, rates and grids may differ.
void CheckParametersCompatible(const ParameterSet& a, const std::string& a_source,
                               const ParameterSet& b, const std::string& b_source);

/// Throws InputError unless the axes of `grid` are the parameters of
/// `parameters` (names, units, order; field "grid axes[i]") and every
/// breakpoint lies inside its parameter's [min, max] (field
/// "grid.axes[i].points[k]", value the breakpoint). Exact comparison: a
/// breakpoint equal to a bound is inside.
void CheckGridWithinParameters(const RectilinearGrid& grid, const std::string& grid_source,
                               const ParameterSet& parameters,
                               const std::string& parameters_source);

/// Throws InputError unless the two models are scheduled the same way (both
/// by parameters with compatible ParameterSets, or both by simplices with the
/// same vertex count) and have the same states, disturbances, control inputs
/// and outputs (names, units, order; fields "states[i]", "disturbances[i]",
/// "inputs[i]", "outputs[i]").
void CheckModelsCompatible(const LpvModel& a, const std::string& a_source, const LpvModel& b,
                           const std::string& b_source);

}  // namespace lpv

#endif  // LPV_MODEL_COMPATIBILITY_H_
