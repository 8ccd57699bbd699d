// Nonlinear plants from files: the `lpv-plant/1` format (docs/formats.md),
// the start of the workflow trim -> linearise -> design -> certify (lesson
// §2, §4): x' = f(x, u, rho), y = h(x, u, rho) in the user's own coordinates
// (not deviations), with names and units, named constants, tabulated data
// called from the expressions (lpv/core/lookup_table.h), and named
// intermediate quantities inlined where they are used.
//
//   {"format": "lpv-plant/1",
//    "name": "...",                                   (optional)
//    "parameters": [...],                             (as lpv-problem/1)
//    "states":  [{"name": "VT", "unit": "ft/s"}, ...],
//    "inputs":  [{"name": "el", "unit": "deg", "min": -25, "max": 25}, ...],
//    "constants": {"g": 32.17, ...},                  (optional)
//    "tables": {"CX": {"breakpoints": [[...], [...]], (optional; 1 to 3
//                      "values": [[...], ...],         axes, values nested
//                      "extrapolation": "linear"}},    by axis or flat)
//    "definitions": [{"name": "qbar", "value": "..."}],  (optional, in order)
//    "f": ["...", ...],                               (one per state)
//    "outputs": [{"name": "an", "unit": "g", "value": "..."}],  (optional)
//    "trim": {"conditions": ["omega = 0", "VT = V", "alpha <= 0.5"],  (optional)
//             "objective": "el^2",               (optional: minimised)
//             "initial": {"VT": 500, "thtl": 0.2}}}  (optional start)
//
// Expressions use the names of the states, inputs, parameters, constants,
// earlier definitions and tables, and the grammar of lpv/core/expression.h.
// After loading, every expression is over the variables (states..., inputs...,
// parameters..., constants...) in this order; derivatives are symbolic
// (exact, tables exact inside their cells).
#ifndef LPV_MODEL_PLANT_FILE_H_
#define LPV_MODEL_PLANT_FILE_H_

#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "lpv/core/expression.h"
#include "lpv/core/lookup_table.h"
#include "lpv/model/parameter.h"

namespace lpv {

/// A state or input with its unit and bounds (inputs: actuator limits;
/// states: the trim's admissible range). Unbounded by default.
struct PlantVariable {
  std::string name;
  std::string unit;
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
};

/// An output y_i = h_i(x, u, rho).
struct PlantOutput {
  std::string name;
  std::string unit;
  Expression value;
};

/// A trim condition: lo <= value <= hi (an equality has lo = hi = 0), from
/// "LHS = RHS", "LHS <= RHS" or "LHS >= RHS" as value = LHS - RHS.
struct PlantTrimCondition {
  std::string text;
  Expression value;
  double lo = 0.0;
  double hi = 0.0;
  bool equality() const { return lo == hi; }
};

/// What a trim solves for besides f = 0 (lpv/trim/trim.h).
struct PlantTrimSpec {
  std::vector<PlantTrimCondition> conditions;
  bool has_objective = false;
  Expression objective;        ///< minimised over (x, u) when has_objective
  std::vector<double> initial; ///< (x, u) start at the first node (n + m; default 0, moved into the bounds)
};

/// The derivatives of a plant at one point (x, u, rho).
struct PlantLinearisation {
  Eigen::VectorXd f;  ///< x' (n)
  Eigen::VectorXd y;  ///< outputs (p)
  Eigen::MatrixXd A;  ///< df/dx (n x n)
  Eigen::MatrixXd B;  ///< df/du (n x m)
  Eigen::MatrixXd C;  ///< dh/dx (p x n)
  Eigen::MatrixXd D;  ///< dh/du (p x m)
};

struct NonlinearPlant {
  std::string source;  ///< file path or the source given to the parser
  std::string name;
  ParameterSet parameters;
  std::vector<PlantVariable> states;
  std::vector<PlantVariable> inputs;
  std::vector<PlantOutput> outputs;
  std::vector<std::string> constant_names;
  std::vector<double> constant_values;
  std::vector<LookupTablePtr> tables;
  std::vector<Expression> f;  ///< one per state, over Variables()
  /// d f_i / d x_j and d f_i / d u_j, then the same for h: rows f then h,
  /// columns x then u ((n + p) x (n + m), row-major).
  std::vector<Expression> jacobian;
  PlantTrimSpec trim;

  std::size_t n_states() const { return states.size(); }
  std::size_t n_inputs() const { return inputs.size(); }
  std::size_t n_outputs() const { return outputs.size(); }
  /// The variable names, in the expressions' order: states, inputs,
  /// parameters, constants.
  std::vector<std::string> Variables() const;
  /// The point of the expressions' variables for (x, u, rho) (sizes n, m,
  /// d; std::invalid_argument otherwise), constants at their values.
  std::vector<double> Point(const Eigen::VectorXd& x, const Eigen::VectorXd& u, const Eigen::VectorXd& rho) const;
  /// f, y and the Jacobians at (x, u, rho), from the exact derivatives.
  /// Entries are NaN where an expression is undefined there.
  PlantLinearisation Linearise(const Eigen::VectorXd& x, const Eigen::VectorXd& u, const Eigen::VectorXd& rho) const;
};

/// Whether `json_text` declares "format": "lpv-plant/1".
bool IsPlantFileText(const std::string& json_text);

/// Parses and validates an lpv-plant/1 document. Throws InputError (source
/// `source`, the field named: "states[2].name", "tables.CX.values", "f[3]")
/// for malformed JSON, unknown keys, a wrong format, bad parameters (the
/// lpv-problem/1 rules), no states, a name used twice among states, inputs,
/// outputs, parameters, constants, tables and definitions (or equal to a
/// built-in function or `pi`), a bound that is not a number or min > max,
/// a constant that is not finite, a malformed table (lookup_table.h's
/// checks: increasing breakpoints, sizes), an unknown extrapolation, f of
/// another length than states, an expression that does not parse, uses an
/// unknown name or calls a table with the wrong number of arguments, a trim
/// condition without exactly one of =, <=, >=, trim conditions with more
/// equalities than inputs (f = 0 and them over-determine x, u), an initial
/// value of a name that is not a state or an input, or more than 512 names
/// in all.
NonlinearPlant ParsePlantFile(const std::string& json_text, const std::string& source);

/// Reads `path` (ReadInputFile's errors) and parses it.
NonlinearPlant LoadPlantFile(const std::string& path);

}  // namespace lpv

#endif  // LPV_MODEL_PLANT_FILE_H_
