// The lesson's axis as LPV functions for certification (§4.1, §5.1, §6):
// the local linearisation about x = 0 (the cubic residual -0.08 x1^3 has no
// linear part),
//   A(rho) = [[0, 1], [-b(rho), -a(rho)]],  Bu(rho) = [[0], [g(rho)]],
// with a = 0.8 + 0.7 rho, b = 1.4 - 0.5 rho, g = 1 / (1 + 0.8 rho), and the
// scheduling parameter rho in the envelope [0, 1] with the implementation's
// rate bound |rho'| <= 0.9 (the schedule filter's rate limit, §3).
#ifndef LPV_EXAMPLES_LESSON_LESSON_LPV_H_
#define LPV_EXAMPLES_LESSON_LESSON_LPV_H_

#include <vector>

#include "lpv/analysis/matrix_function.h"
#include "lpv/model/parameter.h"
#include "lpv/schedule/gain_table.h"

namespace lpv::lesson {

/// A(rho): affine in rho (a polynomial MatrixFunction over one parameter).
MatrixFunctionPtr LessonStateMatrix();
/// Bu(rho) = [0; 1 / (1 + 0.8 rho)], with exact bounds over any cell inside
/// rho > -1.25 (g is positive and decreasing there: sup g = g(lo),
/// sup |g'| = 0.8 g(lo)^2). Cells reaching rho <= -1.25 throw
/// std::invalid_argument (g has a pole at -1.25).
MatrixFunctionPtr LessonInputMatrix();
/// rho in [0, 1] (nominal 0.5) with |rho'| <= rate (rate 0: time-invariant)
/// and `nodes` as its grid. Throws InputError for a negative rate or nodes
/// outside the envelope.
ParameterSet LessonParameters(double rate, const std::vector<double>& nodes);
/// The interpolated closed loop A(rho) - Bu(rho) K(rho) of a lesson table
/// (K multilinear over the table's nodes, as the runtime evaluates it).
MatrixFunctionPtr LessonClosedLoop(const GainTable& table);

}  // namespace lpv::lesson

#endif  // LPV_EXAMPLES_LESSON_LESSON_LPV_H_
