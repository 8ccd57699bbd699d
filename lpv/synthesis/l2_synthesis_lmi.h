// The LMI of LPV state-feedback synthesis with an induced-L2 performance
// channel (issue 6 item 1): for
//   dx/dt = A x + B w + Bu u,   z = C x + D w + Du u,   u = -K(rho) x,
// in the variables Y(rho) = sum_k phi_k(rho) Y_k and W(rho) = sum_k
// phi_k(rho) W_k of a Lyapunov basis (K = W Y^-1, P = Y^-1), the bounded
// real lemma of the closed loop (A_cl = A - Bu K, C_cl = C - Du K),
// multiplied by diag(Y, I, I) on both sides (P' = -Y^-1 Y' Y^-1):
//   H(rho, v) = [ S            B        (C Y - Du W)' ]
//               [ B'           -gamma I  D'           ]  < 0,
//               [ C Y - Du W   D        -gamma I      ]
//   S = A Y + Y A' - Bu W - W' Bu' - sum_j v_j dY/drho_j + 2 alpha Y,
// at every parameter value and rate vertex v. With Y > 0 it gives
// d/dt (x' P x) < gamma |w|^2 - |z|^2 / gamma, so ||z||_2 <= gamma ||w||_2
// from x(0) = 0 for every admissible parameter trajectory (Wu, Yang,
// Packard & Becker, "Induced L2-norm control for LPV systems with bounded
// parameter variation rates", Int. J. Robust Nonlinear Control 6, 1996;
// the state-feedback form of Gahinet & Apkarian's LMI H-infinity synthesis),
// and x' P x <= gamma ||w||_2^2 along the way.
//
// The effort bound [[I, W/mu], [W'/mu, Y]] >= 0 is K Y K' <= mu^2 I: |u| =
// |K x| <= mu on {x' Y^-1 x <= 1}, which contains every state reached with
// gamma ||w||_2^2 <= 1 (Boyd, El Ghaoui, Feron & Balakrishnan, "Linear
// Matrix Inequalities in System and Control Theory", SIAM 1994, §7.2.3).
// It also keeps W bounded when z does not penalise u.
//
// Posed at sample points (as lyapunov_lmi.h), in two forms:
//  - kMinGamma: min gamma s.t. Y(rho_s) >= 0, effort >= 0, -H >= 0: its
//    optimum is the best bound of the class at the samples;
//  - kMargin at a fixed gamma_c: max t s.t. t I <= Y(rho_s) <= y_cap I,
//    effort >= t I, -H(gamma_c) >= t I, t <= 1: a strictly feasible design
//    to verify and tabulate (the cap keeps the problem bounded; H is not
//    homogeneous in Y, so there is no normalisation Y >= I as in the
//    stability design).
#ifndef LPV_SYNTHESIS_L2_SYNTHESIS_LMI_H_
#define LPV_SYNTHESIS_L2_SYNTHESIS_LMI_H_

#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

#include "lpv/analysis/lyapunov_basis.h"
#include "lpv/analysis/lyapunov_lmi.h"
#include "lpv/analysis/matrix_function.h"
#include "lpv/lmi/lmi_problem.h"
#include "lpv/lmi/lmi_solver.h"
#include "lpv/lmi/verdict.h"

namespace lpv {

/// The performance channel w -> z of an L2 design, as functions over the
/// same parameters as A: B n x m_w, C p x n, D p x m_w, Du p x m_u.
struct L2Channel {
  MatrixFunctionPtr B, C, D, Du;
};

struct L2SynthesisLmi {
  LmiProblem problem;
  std::vector<VariableId> Y;  ///< one per basis term (n x n)
  std::vector<VariableId> W;  ///< one per basis term (m_u x n)
  VariableId gamma;           ///< kMinGamma only
  VariableId t;               ///< kMargin only
};

/// Builds the problem for A (n x n) and Bu (n x m_u) and the channel, over
/// the basis' parameters, at the samples and rate vertices. `gamma_fixed`
/// < 0 selects kMinGamma (then `y_cap` is unused); otherwise kMargin at
/// gamma_c = gamma_fixed > 0 with Y <= y_cap I (y_cap > 0). options: the
/// decay rate alpha >= 0 [1/s] and the parameter names; its form and
/// condition bound are not used. `effort_bound` mu > 0. LMI names:
/// "Y >= 0 at <s>" / "Y >= t I at <s>", "Y <= cap I at <s>", "effort at <s>",
/// "bounded real at <s>, rate <v>", "t <= cap"; sampled (LmiRole::kSampled)
/// unless the basis is constant (then the Y and effort LMIs are one
/// required set). Throws InputError (source "L2 synthesis LMI") for no
/// samples or vertices, size mismatches, non-finite data or invalid values.
L2SynthesisLmi BuildL2SynthesisLmi(const MatrixFunction& A, const MatrixFunction& Bu, const L2Channel& channel,
                                   const LyapunovBasis& basis, const std::vector<Eigen::VectorXd>& samples,
                                   const std::vector<Eigen::VectorXd>& rate_vertices,
                                   const LyapunovLmiOptions& options, double effort_bound, double gamma_fixed,
                                   double y_cap);

/// The two-step L2 design of SolveL2Design.
struct L2Design {
  /// kFeasible: Y, W verified (margin form at gamma_design, at t*/2);
  /// kInfeasible: no (Y, W) of the class makes the loop stable at the
  /// samples with a Lyapunov certificate Y > 0 (a verified certificate of
  /// the stability problem), so the class certifies no finite bound (a mode
  /// that neither w nor z sees may still be unstable with a finite gain);
  /// kUnknown otherwise.
  Verdict verdict = Verdict::kUnknown;
  VerdictReport lmi_verdict;  ///< of the last problem solved
  /// min gamma at the samples, an estimate: the larger of the solver's
  /// point's gamma and its dual bound (the point may violate the LMIs by the
  /// solver's tolerance; the dual bound is not verified, so the estimate may
  /// be high). Only gamma_c is derived from it, and the design at gamma_c is
  /// verified; the certified bound is the tabulated loop's analysis.
  double gamma_lmi = std::numeric_limits<double>::quiet_NaN();
  double gamma_design = std::numeric_limits<double>::quiet_NaN();  ///< gamma_c of the design
  double margin = 0.0;  ///< t* of the margin form
  std::vector<Eigen::MatrixXd> Y, W;  ///< per basis term
  int solves = 0;
  std::string solver;
  std::string summary;  ///< one line on what was solved and decided
};

/// Solves kMinGamma, then kMargin at
/// gamma_c = gamma_lmi (1 + slack) + 1e-12
/// with y_cap = 100 times the largest eigenvalue of Y(rho_s) at the first
/// optimum (at least 1e-9), and verifies the margin form's point with t set
/// to t*/2 (lpv/lmi/verdict.h); whenever that gives no verified design, the
/// homogeneous stability problem of state_feedback_lmi.h decides between
/// kInfeasible and kUnknown. Arguments as BuildL2SynthesisLmi; slack > 0.
/// Throws what BuildL2SynthesisLmi throws, and InputError for slack <= 0.
L2Design SolveL2Design(const MatrixFunction& A, const MatrixFunction& Bu, const L2Channel& channel,
                       const LyapunovBasis& basis, const std::vector<Eigen::VectorXd>& samples,
                       const std::vector<Eigen::VectorXd>& rate_vertices, const LyapunovLmiOptions& options,
                       double effort_bound, double slack, LmiSolver& solver, const LmiSolveOptions& solve,
                       const VerdictOptions& verdict);

}  // namespace lpv

#endif  // LPV_SYNTHESIS_L2_SYNTHESIS_LMI_H_
