// The LMI of LPV state-feedback synthesis (issue 6 item 1), in the
// variables Y(rho) = sum_k phi_k(rho) Y_k (symmetric n x n) and W(rho) =
// sum_k phi_k(rho) W_k (m x n) of a Lyapunov basis (lyapunov_basis.h), so
// that K(rho) = W(rho) Y(rho)^-1 (u = -K x) and P = Y^-1 proves the closed
// loop A - Bu K stable: with P = Y^-1, A_cl' P + P A_cl + P' + 2 alpha P < 0
// is, multiplied by Y on both sides (P' = -Y^-1 Y' Y^-1),
//   N(rho, v) = -(A Y + Y A' - Bu W - W' Bu' - sum_j v_j dY/drho_j + 2 alpha Y) > 0
// at every parameter value and rate vertex v; posed at sample points as in
// lyapunov_lmi.h, in two forms:
//  - kMargin: max t s.t. I <= Y(rho_s) <= kappa I, N >= t I, t <= cap, and
//    the effort bound below; the design form;
//  - kFeasibility: Y(rho_s) >= I, N >= I, nothing else: homogeneous, so
//    infeasible exactly when no controller of the class exists at the
//    samples, whatever its gains.
#ifndef LPV_SYNTHESIS_STATE_FEEDBACK_LMI_H_
#define LPV_SYNTHESIS_STATE_FEEDBACK_LMI_H_

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <vector>

#include "lpv/analysis/lyapunov_basis.h"
#include "lpv/analysis/lyapunov_lmi.h"
#include "lpv/analysis/matrix_function.h"
#include "lpv/lmi/lmi_problem.h"

namespace lpv {

/// A pole region imposed on every frozen closed loop at the samples (an LMI
/// region of Chilali & Gahinet, "H-infinity design with pole placement
/// constraints: an LMI approach", IEEE TAC 41(3), 1996): with A_cl = A -
/// Bu K and Y = Y(rho_s),
///  - damping zeta >= min_damping (the sector |arg(-lambda)| <= theta,
///    cos theta = min_damping):
///      [[sin(theta) S, cos(theta) D], [-cos(theta) D, sin(theta) S]] < 0,
///    S = A_cl Y + Y A_cl', D = A_cl Y - Y A_cl';
///  - natural frequency |lambda| <= max_frequency (the disk of that radius
///    about 0): [[-r Y, A_cl Y], [Y A_cl', -r Y]] < 0.
/// Both are affine in Y and W = K Y. They place the poles of each frozen
/// loop (at the samples; the dense check looks between them), which is
/// what coordinated node designs mean (lesson §4), not the poles of the
/// time-varying loop.
struct PoleRegion {
  double min_damping = 0.0;  ///< in [0, 1); 0: no sector
  double max_frequency = std::numeric_limits<double>::infinity();  ///< [rad/s] > 0; inf: no disk
  bool active() const { return min_damping > 0.0 || std::isfinite(max_frequency); }
};

struct StateFeedbackLmi {
  LmiProblem problem;
  std::vector<VariableId> Y;  ///< one per basis term
  std::vector<VariableId> W;  ///< one per basis term
  VariableId t;               ///< kMargin only
};

/// Builds the problem for A (n x n) and Bu (n x m) over the basis'
/// parameters, at the samples and rate vertices (as BuildLyapunovLmi; the
/// same options; condition_bound is kappa). In the kMargin form
/// `effort_bound` mu > 0 adds, per sample, [[mu^2 I, W], [W', Y]] >= 0, i.e.
/// K Y K' <= mu^2 I, so |u| = |K x| <= mu on the invariant ellipsoid
/// {x : x' Y^-1 x <= 1} (Boyd, El Ghaoui, Feron & Balakrishnan, "Linear
/// Matrix Inequalities in System and Control Theory", SIAM 1994, §7.2.3),
/// which contains the unit ball since Y >= I; hence ||K(rho_s)||_2 <= mu.
/// It also keeps the margin problem bounded. LMI names: "Y >= I at <s>",
/// "Y <= kappa I at <s>", "effort at <s>", "synthesis at <s>, rate <v>",
/// "t <= cap", and for a pole region "damping at <s>", "frequency at <s>"
/// (in the kMargin form as -F >= t I, so that the margin also keeps the
/// poles strictly inside; kFeasibility: -F >= I). Throws InputError (source
/// "synthesis LMI") for no samples or vertices, size mismatches, non-finite
/// data or invalid options (a region with min_damping outside [0, 1) or
/// max_frequency not > 0).
StateFeedbackLmi BuildStateFeedbackLmi(const MatrixFunction& A, const MatrixFunction& Bu, const LyapunovBasis& basis,
                                       const std::vector<Eigen::VectorXd>& samples,
                                       const std::vector<Eigen::VectorXd>& rate_vertices,
                                       const LyapunovLmiOptions& options = {}, double effort_bound = 1e3,
                                       const PoleRegion& region = {});

/// The Y-form Lyapunov block at one sample and rate vertex,
///   S = A Y + Y A' - BW - BW' + 2 decay Y - sum_k rate_k Y_k,
/// with Y = Y(rho) and BW = Bu(rho) W(rho) already formed at the sample,
/// `a` = A(rho) (n x n), rate = basis.RateDerivatives(rho, v) and Y_terms
/// the basis' Y_k (one per entry of rate). Shared by the stability and the
/// bounded-real synthesis LMIs. Sizes are the caller's (InputError from the
/// expression algebra when they differ).
LmiExpression YFormLyapunovBlock(const LmiProblem& problem, const Eigen::MatrixXd& a, const LmiExpression& Y,
                                 const LmiExpression& BW, double decay, const Eigen::VectorXd& rate,
                                 const std::vector<VariableId>& Y_terms);

}  // namespace lpv

#endif  // LPV_SYNTHESIS_STATE_FEEDBACK_LMI_H_
