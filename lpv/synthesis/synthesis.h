// LPV state-feedback synthesis with an independent certificate (issue 6
// items 1, 3, 4): solve the synthesis LMI (state_feedback_lmi.h) at sample
// points, tabulate K(rho) = W(rho) Y(rho)^-1 at nodes as the gain table the
// runtime evaluates (K multilinear between nodes, ScheduledController), and
// then, independently of the synthesis:
//  - a dense check of what was designed: at every point of the node axes
//    subdivided `dense_subdivisions` times and every rate vertex, the frozen
//    closed loop A - Bu W Y^-1 is Hurwitz and the Lyapunov inequality with
//    P = Y^-1 holds (the "verified independently");
//  - a whole-set certificate of the loop the runtime will run, A(rho) -
//    Bu(rho) K_table(rho) with the table's interpolation, by Certify with
//    the requested class (the §5.1 cross terms included). The verdict is
//    that certificate's: feasible only over the whole set.
// Box parameter sets here (polytopes: polytopic_synthesis.h, vertex gains
// without a table); parameters with an unbounded rate keep Y and W
// constant in them (lyapunov_basis.h).
#ifndef LPV_SYNTHESIS_SYNTHESIS_H_
#define LPV_SYNTHESIS_SYNTHESIS_H_

#include <Eigen/Core>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "lpv/analysis/certify.h"
#include "lpv/analysis/l2_gain.h"
#include "lpv/lmi/lmi_solver.h"
#include "lpv/lmi/verdict.h"
#include "lpv/model/lpv_model.h"
#include "lpv/schedule/gain_table.h"
#include "lpv/synthesis/l2_synthesis_lmi.h"
#include "lpv/synthesis/state_feedback_lmi.h"

namespace lpv {

/// Options of SynthesizeModel (defaults here only).
struct SynthesisOptions {
  LyapunovClass lyapunov;        ///< class of Y(rho) and W(rho) (default constant)
  double decay_rate = 0.0;       ///< alpha [1/s] imposed on the design
  double condition_bound = 1e4;  ///< I <= Y <= kappa I at the samples
  /// mu: ||K(rho_s)|| <= mu at the nodes (|K x| <= mu on {x' Y^-1 x <= 1});
  /// the design maximises the margin t within it (the smallest margin of
  /// the stability LMI and, with a pole region, of the region LMIs). When
  /// the margin form gives no verified design (the effort bound or the
  /// region too tight, or the solver's point not verified), the
  /// feasibility form's controller (no effort bound) is used and the report
  /// says so.
  double effort_bound = 100.0;
  /// Damping and natural-frequency bounds on every frozen loop at the nodes
  /// (state_feedback_lmi.h; default none).
  PoleRegion region;
  /// Polya order d of the polytopic synthesis with a polytopic Bu
  /// (polytopic_synthesis.h; 0..8).
  int polya_order = 0;
  int min_axis_samples = 5;      ///< sample and node axes (SampleAxes)
  int dense_subdivisions = 8;    ///< of each node interval, for the dense check
  LmiSolveOptions solve;
  VerdictOptions verdict;
  /// The independent certification of the tabulated loop (its lyapunov
  /// and decay_rate are set from the fields above).
  CertifyOptions certify;
  /// Reference feedforward for tracking: when not empty (p x n with p the
  /// number of inputs), each node's Kr = (C (Bu K - A)^-1 Bu)^-1, the unit
  /// DC gain from r to y = C x of the frozen loop (u = -K x + Kr r), and the
  /// table's references are `references` (p signals). Empty: Kr is m x 0.
  Eigen::MatrixXd tracked_output;
  SignalList references;
  /// An L2 design (l2_synthesis_lmi.h) instead of the stability margin:
  /// minimise the bound gamma on ||z||_2 / ||w||_2 at the nodes, design at
  /// gamma_c = gamma_lmi (1 + l2_slack), and certify the tabulated loop's
  /// L2 gain over the whole set (L2GainReport; its lyapunov is set from
  /// above). The effort bound is then |u| <= mu on {x' Y^-1 x <= 1} (not a
  /// bound on ||K||, since Y is not normalised). Not combined with a pole
  /// region (InputError).
  bool l2 = false;
  double l2_slack = 0.05;  ///< > 0
  L2GainOptions l2_gain;
  /// Throws InputError for values outside their ranges.
  void Check() const;
};

/// The dense check of the design (see the file comment).
struct SynthesisDenseCheck {
  bool passed = false;
  std::size_t points = 0;
  double worst_abscissa = 0.0;  ///< largest spectral abscissa of A - Bu W Y^-1
  /// smallest lambda_min of -(A_cl'P + P A_cl + P' + 2 alpha P), P = Y^-1;
  /// -inf where Y is not positive definite or the data are not finite.
  double worst_margin = 0.0;
  Eigen::VectorXd worst_point;
  /// Over the modes of A - Bu W Y^-1 at the dense points: the smallest
  /// damping ratio and the largest natural frequency [rad/s].
  double worst_damping = 1.0;
  double largest_frequency = 0.0;
};

/// The pole region (options.region) checked on the frozen loops by their
/// eigenvalues, independently of the LMI: at the nodes (what the LMI
/// imposes; `passed` is about these, with a 1e-9 allowance for rounding;
/// it does not enter the verdict, which is the tabulated loop's stability
/// certificate),
/// and over the dense points for the tabulated loop as the runtime
/// interpolates it (reported, not required: between the nodes the poles
/// move).
struct RegionCheck {
  bool checked = false;  ///< options.region is active
  bool passed = false;
  double node_worst_damping = 1.0, node_largest_frequency = 0.0;
  double table_worst_damping = 1.0, table_largest_frequency = 0.0;
};

/// The L2 part of a synthesis (SynthesisOptions::l2).
struct L2SynthesisCheck {
  bool requested = false;
  double gamma_lmi = std::numeric_limits<double>::quiet_NaN();     ///< min gamma at the nodes
  double gamma_design = std::numeric_limits<double>::quiet_NaN();  ///< gamma_c of the design
  /// The dense check's smallest lambda_min of minus the bounded real
  /// matrix of A - Bu W Y^-1, C - Du W Y^-1 with P = Y^-1 at gamma_c (over the
  /// dense points and rate vertices; > 0: the design's bound holds there).
  double dense_margin = std::numeric_limits<double>::quiet_NaN();
  /// The tabulated loop's L2 gain bound over the whole set (independent of
  /// the design's Y): certified.gamma is the product's answer.
  L2GainReport certified;
};

struct SynthesisReport {
  /// Of the tabulated loop's certification (feasible: certified over the
  /// whole set; with l2 also its L2 gain); infeasible when the synthesis LMI
  /// is proven infeasible, or the tabulated loop's certificate class is.
  Verdict verdict = Verdict::kUnknown;
  VerdictReport lmi_verdict;  ///< the synthesis LMI's (margin or feasibility form)
  /// t* of the margin form: the smallest margin over the stability LMI and
  /// the pole-region LMIs (0 when the feasibility form's design is used).
  /// Raw: it grows with the scale of Y (I <= Y <= kappa I), so it is no
  /// figure of merit; design_decay_rate is.
  double margin = 0.0;
  /// The design's decay rate at the samples, alpha + t* / (2 max_c
  /// lambda_max(Y_c)) [1/s]: with N >= t* I, V = x' Y^-1 x decays at least
  /// that fast at the nodes (0 without a margin-form design). The tabulated
  /// loop's certified figure is closed_loop.certified_decay_rate.
  double design_decay_rate = 0.0;
  bool effort_bound_met = false;
  LyapunovBasis basis;
  std::vector<Eigen::MatrixXd> Y, W;
  std::vector<std::vector<double>> node_axes;
  std::vector<Eigen::VectorXd> nodes;  ///< first axis slowest
  std::vector<Eigen::MatrixXd> K;      ///< at the nodes
  std::shared_ptr<const GainTable> table;
  SynthesisDenseCheck dense;
  RegionCheck region;
  CertifyReport closed_loop;  ///< the tabulated loop's certification
  L2SynthesisCheck l2;
  std::string solver;
  int solves = 0;
  /// What makes the design questionable though it verifies: with l2, a
  /// control direction not penalised in z at a node (Du of column rank
  /// < m; the infimum gamma is approached as ||K|| grows). Also in summary.
  std::vector<std::string> warnings;
  std::string summary;
};

/// Synthesises u = -K(rho) x for `model` (needs Bu; with options.l2 also B
/// and C, while D and Du default to zero). A polytopic model goes to
/// SynthesizePolytope (polytopic_synthesis.h: vertex gains, constant Y).
/// Throws InputError for a model without Bu (or B, C for l2), or invalid
/// options.
SynthesisReport SynthesizeModel(const LpvModel& model, LmiSolver& solver, const SynthesisOptions& options);

/// The same for A (n x n) and Bu (n x m) given as functions over the box of
/// `parameters` (nodes from the parameters' grids and the functions'
/// breakpoints); `states` and `inputs` name the table's signals and `name`
/// the table; `channel` is the performance channel of an L2 design (needed
/// when options.l2, ignored otherwise). Throws InputError for size
/// mismatches, a tracked output of the wrong size or with singular DC gain
/// at a node, a missing channel, or invalid options.
SynthesisReport Synthesize(const MatrixFunctionPtr& A, const MatrixFunctionPtr& Bu, const ParameterSet& parameters,
                           const SignalList& states, const SignalList& inputs, const std::string& name,
                           LmiSolver& solver, const SynthesisOptions& options, const L2Channel* channel = nullptr);

}  // namespace lpv

#endif  // LPV_SYNTHESIS_SYNTHESIS_H_
