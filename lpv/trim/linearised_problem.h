// The linearisation of a plant file at its trims, as a gridded lpv-problem/1
// model (issue 26 item 3, lesson §2): at every grid node, A = df/dx,
// Bu = df/du, C = dh/dx, Du = dh/du from the exact derivatives at the trim,
// with the trims themselves (the "trim" key: x, u, y per node), in the
// plant's own ordering, names and units, so that every local model of the
// table is in one coordinate system.
#ifndef LPV_TRIM_LINEARISED_PROBLEM_H_
#define LPV_TRIM_LINEARISED_PROBLEM_H_

#include <nlohmann/json.hpp>

#include "lpv/model/plant_file.h"
#include "lpv/trim/trim.h"

namespace lpv {

/// The lpv-problem/1 document (parameters as in the plant file with their
/// grids, states, inputs, outputs with units, A, Bu and, with outputs, C and
/// Du gridded, "trim"). Throws InputError naming the plant when a node has
/// no trim (nothing is written for a failed node) or a derivative is not
/// finite at a trim.
nlohmann::ordered_json LinearisedProblemJson(const NonlinearPlant& plant, const TrimReport& trims);

}  // namespace lpv

#endif  // LPV_TRIM_LINEARISED_PROBLEM_H_
