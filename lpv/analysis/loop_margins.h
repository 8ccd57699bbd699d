// Classical and disk stability margins of a frozen state-feedback loop
// (§9.1), the loop broken at one plant input at a time: for u = -K x,
//   L_i(s) = K_i (sI - A_o)^{-1} B_i,   A_o = A - sum_{j != i} B_j K_j
// (K_i the i-th row of K, B_i the i-th column of B, the other loops closed;
// the loop is closed by 1 + L_i(s) = 0). Valid for open loops that are
// unstable (a missile's pitch axis, an inverted pendulum) as well as stable
// ones:
//  - Gain margins: the loop with its gain scaled by a real factor k > 0,
//    A_o - k B_i K_i, loses stability only at a critical gain k = -1 /
//    L_i(jw) where L_i(jw) is real and negative (w >= 0). The critical
//    gains are found on a frequency sweep (sign changes of Im L, refined),
//    and the interval (k_lo, k_hi) around k = 1 in which the loop is stable
//    is then confirmed by the eigenvalues of A_o - k B_i K_i, so that the
//    margins agree with the Nyquist criterion whatever the number of open-
//    loop unstable poles (an unstable open loop has k_lo > 0: a lower gain
//    margin, the gain may not drop below k_lo).
//  - Phase margin: at every gain crossover |L_i(jw)| = 1 the phase offset
//    arg L_i + 180 degrees, wrapped to (-180, 180]; its absolute value is
//    the phase (lag or lead) that brings L_i to -1 there, and the smallest
//    over the crossovers is the phase margin. Wrapping matters: a crossover
//    at arg L = +11 degrees is 169 degrees from -180, not -169.
//  - Disk margin (balanced, skew 0; Seiler, Packard and Gahinet, "An
//    introduction to disk margins", IEEE Control Systems 40(5), 2020):
//    alpha = 1 / max_w |S - T| / 2 with S = 1 / (1 + L), T = L / (1 + L):
//    the loop stays stable for every simultaneous gain and phase change f in
//    the disk D(alpha), which gives the gain range [(2 - alpha) / (2 +
//    alpha), (2 + alpha) / (2 - alpha)] and the phase range +-2 atan(alpha /
//    2).
// The nominal loop must be stable for margins to mean anything: otherwise
// `closed_loop_stable` is false and the margins are 0.
#ifndef LPV_ANALYSIS_LOOP_MARGINS_H_
#define LPV_ANALYSIS_LOOP_MARGINS_H_

#include <Eigen/Core>
#include <vector>

namespace lpv {

/// Margins of one loop-at-input channel.
struct LoopMargins {
  /// Every eigenvalue of A - B K (all loops closed) has a negative real part.
  bool closed_loop_stable = false;
  /// Eigenvalues of A_o (this loop open, the others closed) in the open
  /// right half-plane: the Nyquist plot of L must encircle -1 this many
  /// times counter-clockwise for the closed loop to be stable.
  int open_loop_unstable_poles = 0;
  /// The loop is stable for gain factors k in (lower_gain_margin,
  /// upper_gain_margin): lower 0 when the gain may drop to 0 (a stable open
  /// loop), upper +inf when it may grow without bound.
  double lower_gain_margin = 0.0;
  double upper_gain_margin = 0.0;
  /// The same in decibels, 20 log10 (lower: <= 0, -inf for 0; upper: >= 0).
  double lower_gain_margin_db = 0.0;
  double upper_gain_margin_db = 0.0;
  /// The smaller relative change of either side, min(upper, 1 / lower) (>= 1
  /// for a stable loop): the factor by which the gain may change before
  /// instability. +inf when neither side is bounded.
  double gain_margin = 0.0;
  double gain_margin_frequency = 0.0;  ///< [rad/s] where the nearer critical gain is (0 when inf)
  /// Smallest |arg L + 180 degrees| (wrapped) over the gain crossovers
  /// [degrees, in [0, 180]]; +inf when |L| never crosses 1.
  double phase_margin_deg = 0.0;
  double phase_margin_frequency = 0.0;  ///< [rad/s] the gain crossover (0 when inf)
  /// alpha of the balanced disk margin (file comment); 0 when unstable.
  double disk_margin = 0.0;
  double disk_margin_frequency = 0.0;  ///< [rad/s] where |S - T| is largest (+inf: at high frequency)
  /// The disk's gain range [lower, upper] (lower >= 0, upper +inf when
  /// alpha >= 2) and phase range +-disk_phase_margin_deg.
  double disk_lower_gain = 0.0;
  double disk_upper_gain = 0.0;
  double disk_phase_margin_deg = 0.0;
};

/// Options of the frequency sweep.
struct LoopMarginOptions {
  /// Sweep range [rad/s]; widened to cover 1e-3 to 1e3 times the moduli of
  /// the open- and closed-loop eigenvalues (frequencies below min_frequency
  /// are represented by w = 0, which is always examined).
  double min_frequency = 1e-3;
  double max_frequency = 1e3;
  int points = 2000;  ///< log-spaced sweep points per decade group; crossings refined by bisection
};

/// The margins of every input channel of u = -K x for dx/dt = A x + B u
/// (A n x n, B n x m, K m x n). std::invalid_argument for wrong sizes,
/// non-finite data or invalid options.
std::vector<LoopMargins> InputLoopMargins(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                          const Eigen::MatrixXd& K, const LoopMarginOptions& options = {});

}  // namespace lpv

#endif  // LPV_ANALYSIS_LOOP_MARGINS_H_
