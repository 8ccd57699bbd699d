// The lesson's scheduled loop as a nonlinear loop for falsification (issue
// 5 item 1): the axis with its cubic term (lesson_axis.h) and the feedback
// of a lesson gain table, u = clamp(-K(rho) x, -8, 8) (the runtime's control
// limit; zero reference, so Kr does not act), with rho(t) the exogenous
// schedule that an adversary chooses within the rate bound. x = 0 is an
// equilibrium for every rho; the linearisation there is the interpolated
// LPV closed loop LessonClosedLoop(table).
#ifndef LPV_EXAMPLES_LESSON_LESSON_FALSIFY_H_
#define LPV_EXAMPLES_LESSON_LESSON_FALSIFY_H_

#include <memory>

#include "lpv/falsify/nonlinear_falsifier.h"
#include "lpv/schedule/gain_table.h"

namespace lpv::lesson {

/// Throws InputError (source "lesson falsify: table") for a table that is
/// not over one parameter "rho" with 2 states and 1 input, or whose trims
/// are not zero (then x = 0 is not the equilibrium).
NonlinearLoop LessonNonlinearLoop(std::shared_ptr<const GainTable> table);

}  // namespace lpv::lesson

#endif  // LPV_EXAMPLES_LESSON_LESSON_FALSIFY_H_
