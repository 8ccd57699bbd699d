// Closed-form node design of the lesson's axis (§4.1): pole placement of
//   s^2 + (a + g k2) s + (b + g k1)  to  s^2 + 2 zeta wn s + wn^2,
// zeta = 0.85, wn(rho) = 2.2 - 0.4 rho, giving
//   k1 = (wn^2 - b) / g,  k2 = (2 zeta wn - a) / g,  kr = wn^2 / g
// for u = -k1 x1 - k2 x2 + kr r.
#ifndef LPV_EXAMPLES_LESSON_LESSON_DESIGN_H_
#define LPV_EXAMPLES_LESSON_LESSON_DESIGN_H_

#include <string>
#include <vector>

#include "lpv/schedule/gain_table.h"

namespace lpv::lesson {

/// Desired damping ratio of every node (§4.1).
inline constexpr double kDesignDamping = 0.85;

/// Gains of one node.
struct LessonNodeGains {
  double rho;  ///< node location (dimensionless).
  double k1;   ///< position gain.
  double k2;   ///< rate gain.
  double kr;   ///< reference feedforward gain.
};

/// Desired natural frequency wn(rho) = 2.2 - 0.4 rho [rad/s].
double LessonNaturalFrequency(double rho);

/// The closed-form design at one node (no validation; rho != -1.25).
LessonNodeGains DesignLessonNode(double rho);

/// Throws InputError (source `source`, field "nodes[i]") unless `nodes` has at
/// least two entries, all finite, strictly increasing and inside the
/// envelope [0, 1].
void ValidateLessonNodes(const std::vector<double>& nodes, const std::string& source = "lesson");

/// The design at each node (validated as ValidateLessonNodes).
std::vector<LessonNodeGains> DesignLessonNodes(const std::vector<double>& nodes);

/// A GainTable "lesson" v1 on the 1-D grid rho = nodes: states (position,
/// rate), input u, reference r; K = [k1 k2], Kr = [kr], zero trim. Throws as
/// ValidateLessonNodes.
GainTable MakeLessonGainTable(const std::vector<double>& nodes);

/// The lesson's default nodes {0, 0.5, 1}.
std::vector<double> DefaultLessonNodes();

}  // namespace lpv::lesson

#endif  // LPV_EXAMPLES_LESSON_LESSON_DESIGN_H_
