// Stability-preserving interpolation of a gain table (issue 6 item 2),
// driven by the certificate, compared with plain linear interpolation.
//
// From a plant (A, Bu over a parameter box) and node gains (a gain table
// whose grid matches the plant's parameters), InterpolateTable:
//  1. solves the interpolation LMI (interpolation_lmi.h) for nodal Y_c > 0
//     with W_c = K_c Y_c, at the plant's rate bounds; when that has no
//     verified solution, again with every rate 0 (frozen stability only);
//     when that fails too, the feasibility form decides whether any nodal
//     Y exists (infeasible then comes with a verified certificate);
//  2. tabulates K(rho) = W(rho) Y(rho)^-1 on the node axes refined
//     `table_subdivisions` times (the original nodes keep their gains to
//     rounding; Kr, x_trim and u_trim are interpolated multilinearly from
//     the original nodes), which is the table the runtime then evaluates
//     with its usual multilinear interpolation;
//  3. certifies, independently of step 1 and with the requested Lyapunov
//     class, both the original table's loop (plain linear interpolation of
//     K) and the refined table's, as the runtime interpolates them (the
//     §5.1 cross terms included), each with its dense frozen check;
//  4. optionally runs the falsifier (lpv/falsify) on both loops at the
//     plant's rates: the worst periodic schedule found and its growth rate,
//     confirmed by a CVODE simulation.
// The verdict is the refined table's certificate (feasible only over the
// whole set at the plant's rate bounds), and only such a table is
// `stability_preserving`: a refined table whose loop is not certified at the
// stated rates (nodal Y found for frozen parameters only, a certificate that
// fails between the nodes, a falsifier counterexample) is reported with
// what was and was not shown (`findings`), never as stability-preserving.
#ifndef LPV_SYNTHESIS_GAIN_INTERPOLATION_H_
#define LPV_SYNTHESIS_GAIN_INTERPOLATION_H_

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "lpv/analysis/certify.h"
#include "lpv/falsify/falsifier.h"
#include "lpv/lmi/lmi_solver.h"
#include "lpv/lmi/verdict.h"
#include "lpv/model/lpv_model.h"
#include "lpv/schedule/gain_table.h"

namespace lpv {

/// Options of InterpolateTable (defaults here only).
struct InterpolationOptions {
  /// LMI sample intervals per cell axis (1..1000; intervals + 1 samples,
  /// both ends included; edge cells also reach out to the parameter box).
  int cell_samples = 8;
  int table_subdivisions = 8;    ///< each node interval of the output table split into this many (1..1000)
  double decay_rate = 0.0;       ///< alpha [1/s] imposed on the interpolation LMI and the certificates
  double condition_bound = 1e4;  ///< kappa: I / kappa <= Y_c <= I in the margin form
  bool falsify = true;           ///< run the falsifier on both loops
  LmiSolveOptions solve;
  VerdictOptions verdict;
  /// The certification of both tables (its decay_rate is set from above;
  /// its lyapunov is the class of the certificates, default affine: with
  /// equal Y_c, K = W Y^-1 is the plain interpolation itself, so the
  /// interpolations that differ from it come from a varying Y, whose loops
  /// a parameter-dependent P certifies as a rule).
  CertifyOptions certify = AffineCertify();
  static CertifyOptions AffineCertify();
  FalsifyOptions falsifier;      ///< rate NaN: the plant's bounds
  /// Throws InputError for values outside their ranges.
  void Check() const;
};

/// How far the LMI step got.
enum class InterpolationLevel {
  kRateBounded,  ///< Y found at the plant's rate bounds
  kFrozen,       ///< Y found for frozen parameters only (every rate 0)
  kNone,         ///< no nodal Y (proven when lmi_verdict is infeasible)
};
/// "rate-bounded", "frozen", "none".
const char* InterpolationLevelName(InterpolationLevel level);

struct InterpolationReport {
  /// Of the refined table's certification (feasible: over the whole set
  /// at the plant's rates). Without a refined table (level kNone):
  /// infeasible when the interpolation LMI is proven infeasible at its
  /// samples even for frozen parameters (verified certificate; the plain
  /// table may still be certified, see `plain`), unknown when it was not
  /// solved.
  Verdict verdict = Verdict::kUnknown;
  InterpolationLevel level = InterpolationLevel::kNone;
  VerdictReport lmi_verdict;  ///< of the last interpolation LMI solved
  double lmi_margin = 0.0;    ///< its t* (the margin form's; verified at t*/2), 0 otherwise
  std::string lmi_form;       ///< "margin", "feasibility" (Y_c >= I, N >= I) or "" (none)
  std::vector<Eigen::MatrixXd> Y;  ///< per node of the input table (first axis slowest)
  /// The refined table (null when level is kNone).
  std::shared_ptr<const GainTable> table;
  /// Largest |K_refined - K_given| (max entry) over the original nodes.
  double node_deviation = 0.0;
  double largest_gain_given = 0.0;    ///< max ||K_c||_2 over the input table's nodes
  double largest_gain_refined = 0.0;  ///< over the refined table's nodes
  CertifyReport plain;      ///< the input table's loop (plain interpolation)
  CertifyReport preserved;  ///< the refined table's loop
  /// options.falsify: plain_falsify was run, and preserved_falsify too
  /// when there is a refined table.
  bool falsified = false;
  FalsifyReport plain_falsify, preserved_falsify;
  int solves = 0;
  /// The refined table's loop is certified over the whole set at the
  /// plant's rate bounds (verdict feasible): only then may the table be
  /// used or written as stability-preserving.
  bool stability_preserving = false;
  /// What was shown and what was not, one sentence each, in order: the
  /// level of the nodal Y, each loop's certificate, the falsifier's
  /// findings, and a comparison of the two tables when the refined one is
  /// not certified.
  std::vector<std::string> findings;
  std::string summary;
};

/// See the file comment. `model` needs Bu and a parameter box; `table` must
/// match it (lpv::CheckTableMatchesModel). Throws InputError for those, for
/// invalid options, and for problems too large (more than 200000 LMI
/// blocks, or a refined table of more than 10^6 nodes).
InterpolationReport InterpolateTable(const LpvModel& model, const GainTable& table, LmiSolver& solver,
                                     const InterpolationOptions& options);

}  // namespace lpv

#endif  // LPV_SYNTHESIS_GAIN_INTERPOLATION_H_
