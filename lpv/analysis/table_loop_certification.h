// Certifying a gain table on its plant, as a workflow (§5.1, §6, §9.1): the
// interpolated closed loop A(rho) - Bu(rho) K(rho) (K multilinear between
// the table's nodes, as the runtime evaluates it) certified for each
// Lyapunov class at the parameters' rate bounds, each class's largest
// certified rate bound searched (lpv::Search, "rate"), and the frozen
// loop-at-input margins at the nodes and on the dense off-grid set. The
// report prints itself for people (FullReport), as `lpv certify lesson`
// shows it; `lpv certify FILE --table` certifies one class of the same loop.
#ifndef LPV_ANALYSIS_TABLE_LOOP_CERTIFICATION_H_
#define LPV_ANALYSIS_TABLE_LOOP_CERTIFICATION_H_

#include <string>
#include <vector>

#include "lpv/analysis/certify.h"
#include "lpv/analysis/matrix_function.h"
#include "lpv/analysis/search.h"
#include "lpv/analysis/table_certification.h"
#include "lpv/schedule/gain_table.h"

namespace lpv {

/// Options of CertifyTableLoop (defaults here only).
struct TableLoopCertificationOptions {
  /// Everything but the class (lyapunov is set per class).
  CertifyOptions certify;
  /// The classes, in order; empty: constant, affine, poly:2.
  std::vector<LyapunovClass> classes;
  /// Search each class's largest certified rate bound.
  bool search_rates = true;
};

/// One class's outcome.
struct TableLoopClassResult {
  CertifyReport report;  ///< at the parameters' rate bounds
  bool searched = false;
  SearchResult search;   ///< when searched: the rate bracket
};

/// The outcome of CertifyTableLoop.
struct TableLoopCertificationReport {
  std::vector<TableLoopClassResult> classes;  ///< in the order of the options
  TableMarginReport margins;
  /// The frozen check, the node modes with their margins, the loop margins,
  /// and one row per class (verdict at the rate bound, guarantee, largest
  /// certified rate with its bracket); lines indented by two spaces, each
  /// ending in a newline. `rate_label`: the column heading of the verdicts
  /// ("at |rho'| <= 0.9").
  std::string FullReport(const std::string& rate_label) const;
};

/// Certifies `table` on the plant dx/dt = A(rho) x + Bu(rho) u over
/// `parameters` (the table's axes, same order; their rate bounds are the
/// ones certified). Throws InputError for invalid options or a table that
/// does not fit the plant (sizes, axes), as Certify and Search do.
TableLoopCertificationReport CertifyTableLoop(const MatrixFunctionPtr& A, const MatrixFunctionPtr& Bu,
                                              const GainTable& table, const ParameterSet& parameters,
                                              LmiSolver& solver, const TableLoopCertificationOptions& options);

}  // namespace lpv

#endif  // LPV_ANALYSIS_TABLE_LOOP_CERTIFICATION_H_
