// Trim of a nonlinear plant over its scheduling grid (lesson §2, issue 26
// item 2): at every grid node rho, (x, u) with f(x, u, rho) = 0, the plant
// file's trim conditions (lpv/model/plant_file.h: equalities such as
// "VT = V", inequalities such as "alpha <= 0.4") and the state and input
// bounds, solved as a nonlinear program (lpv/core/nlp_solver.h: Ipopt) with
// the exact Jacobian and the exact Hessian of the Lagrangian (symbolic
// derivatives; tables exact inside their cells).
//
// Continuation: the node nearest the nominal point starts from the file's
// initial guess; every other node is warm-started from an adjacent grid
// node (one index step along one axis) that converged, in breadth-first
// order, so the family follows one branch of trims through the grid. A node
// whose solve fails, or whose residual |f| or condition violation exceeds
// the tolerance, is reported as not converged and has no trim.
#ifndef LPV_TRIM_TRIM_H_
#define LPV_TRIM_TRIM_H_

#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "lpv/core/nlp_solver.h"
#include "lpv/model/plant_file.h"

namespace lpv {

struct TrimOptions {
  NlpOptions nlp;
  /// Largest |f_i| and condition or bound violation of a converged trim,
  /// relative to max(1, max_j |(x, u)_j|) at the trim (the plant's own units).
  double tolerance = 1e-8;
};

/// One node's outcome.
struct TrimNode {
  Eigen::VectorXd rho;       ///< the node (one entry per parameter)
  bool converged = false;    ///< a trim: solved, residual and conditions within tolerance
  Eigen::VectorXd x, u, y;   ///< the trim (the last iterate when not converged)
  double residual = 0.0;     ///< max_i |f_i(x, u, rho)|
  double violation = 0.0;    ///< largest violation of the conditions and bounds
  int iterations = 0;
  /// The node it was warm-started from (flat grid index), or -1 for the
  /// initial guess.
  long started_from = -1;
  std::string status;        ///< "converged" or why not
};

struct TrimReport {
  std::vector<TrimNode> nodes;  ///< in the grid's flat order
  std::size_t converged = 0;
  /// "continuation from the node nearest the nominal point, rho = ..." and
  /// the branch's start; says so when the conditions leave the trim
  /// non-unique (fewer equalities than inputs and no objective).
  std::string branch;
  std::string summary;
};

/// Trims `plant` at every node of its parameters' grid. Throws InputError
/// for a plant without parameters (nothing to schedule) or more than 100000
/// nodes.
TrimReport TrimPlant(const NonlinearPlant& plant, NlpSolver& solver, const TrimOptions& options = {});

/// Trims at one point from `start` ((x, u), n + m entries).
TrimNode TrimAt(const NonlinearPlant& plant, const Eigen::VectorXd& rho, const std::vector<double>& start,
                NlpSolver& solver, const TrimOptions& options = {});

}  // namespace lpv

#endif  // LPV_TRIM_TRIM_H_
