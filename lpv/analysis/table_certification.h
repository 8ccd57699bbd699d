// Certifying a gain table (§5.1, §6, §9.1): the true interpolated closed
// loop A(rho) - Bu(rho) K(rho) (lpv/analysis/closed_loop.h) certified over
// the whole envelope at the implementation's rate bound, with the frozen
// loop-at-input margins at the nodes and on the dense off-grid set.
#ifndef LPV_ANALYSIS_TABLE_CERTIFICATION_H_
#define LPV_ANALYSIS_TABLE_CERTIFICATION_H_

#include <string>
#include <vector>

#include "lpv/analysis/certify.h"
#include "lpv/analysis/loop_margins.h"
#include "lpv/analysis/matrix_function.h"

namespace lpv {

/// Loop-at-input margins at one frozen point.
struct MarginPoint {
  Eigen::VectorXd rho;
  std::string label;
  std::vector<LoopMargins> margins;  ///< one per input channel
};

/// Margins at the nodes and the worst over the dense set.
struct TableMarginReport {
  std::vector<MarginPoint> nodes;
  MarginPoint worst_gain;   ///< smallest gain margin (min(upper, 1 / lower)) over channels and points
  MarginPoint worst_phase;  ///< smallest phase margin
  MarginPoint worst_disk;   ///< smallest disk margin
  double min_gain_margin = 0.0;
  /// Over channels and points: the largest lower gain margin and the
  /// smallest upper one (the gain range every frozen loop tolerates).
  double max_lower_gain_margin = 0.0;
  double min_upper_gain_margin = 0.0;
  double min_phase_margin_deg = 0.0;
  double min_disk_margin = 0.0;
  /// Points where the frozen closed loop is not stable (margins 0 there).
  long unstable_points = 0;
  long points = 0;
};

/// The margins of u = -K(rho) x for dx/dt = A(rho) x + Bu(rho) u at the
/// nodes (product of `nodes`) and on the dense set of DenseFrozenPoints.
/// std::invalid_argument for inconsistent sizes.
TableMarginReport AnalyseTableMargins(const MatrixFunction& A, const MatrixFunction& Bu,
                                      const MatrixFunction& K,
                                      const std::vector<std::vector<double>>& nodes,
                                      const std::vector<std::string>& names,
                                      const FrozenAnalysisOptions& options = {},
                                      const LoopMarginOptions& sweep = {});

/// One line for people: "loop at input (N frozen points): every loop
/// tolerates gain factors in [0.27, inf] (-11.4 dB, inf dB); smallest gain
/// margin ... at ..., smallest phase margin 89 deg at ..., smallest disk
/// margin ... at ...".
std::string TableMarginLine(const TableMarginReport& r);
/// "gain [0.27, inf] (-11.4 dB, inf dB), phase 89 deg, disk 0.9 (gain [..],
/// phase +-48 deg)" for one channel.
std::string ChannelMarginText(const LoopMargins& m);

}  // namespace lpv

#endif  // LPV_ANALYSIS_TABLE_CERTIFICATION_H_
