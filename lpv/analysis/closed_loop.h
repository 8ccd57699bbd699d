// The true interpolated closed loop of a plant and a scheduled state
// feedback (§5.1): A_cl(rho) = A(rho) - Bu(rho) K(rho), with K interpolated
// exactly as the runtime does (multilinear over the gain table's grid,
// clamped to it), so that the B(rho) K(rho) cross terms between the nodes
// are part of what is certified, not the convex interpolation of the node
// closed loops.
#ifndef LPV_ANALYSIS_CLOSED_LOOP_H_
#define LPV_ANALYSIS_CLOSED_LOOP_H_

#include "lpv/analysis/matrix_function.h"
#include "lpv/model/lpv_model.h"
#include "lpv/schedule/gain_table.h"

namespace lpv {

/// K(rho) of a gain table (m x n) as a gridded MatrixFunction over the
/// table's grid: its breakpoints are the table's nodes.
MatrixFunctionPtr GainFunction(const GainTable& table);

/// A - Bu K for functions over the same parameters (Bu n x m, K m x n).
/// std::invalid_argument for inconsistent sizes.
MatrixFunctionPtr ClosedLoopFunction(MatrixFunctionPtr A, MatrixFunctionPtr Bu, MatrixFunctionPtr K);

/// The closed loop's performance output C - Du K for functions over the
/// same parameters (Du p x m, K m x n; std::invalid_argument otherwise).
MatrixFunctionPtr ClosedLoopOutput(MatrixFunctionPtr C, MatrixFunctionPtr Du, MatrixFunctionPtr K);

/// The closed loop of a model (parameters, with Bu) and a table that
/// matches it (lpv::CheckTableMatchesModel; InputError otherwise, and for a
/// model without Bu).
MatrixFunctionPtr ClosedLoopFunction(const LpvModel& model, const GainTable& table,
                                     const std::string& model_source);

}  // namespace lpv

#endif  // LPV_ANALYSIS_CLOSED_LOOP_H_
