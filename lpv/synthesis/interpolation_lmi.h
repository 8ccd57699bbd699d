// The LMI of stability-preserving gain interpolation (issue 6 item 2).
//
// Given gains K_c at the nodes of a rectilinear grid (a gain table), look
// for symmetric Y_c > 0 at the same nodes and interpolate the pair (Y, W)
// with W_c = K_c Y_c instead of K itself:
//   Y(rho) = sum_c w_c(rho) Y_c,  W(rho) = sum_c w_c(rho) K_c Y_c,
//   K(rho) = W(rho) Y(rho)^-1,
// with w_c the multilinear hat weights of the grid (the runtime's own
// interpolation weights). K(rho_c) = K_c at every node exactly, and between
// the nodes P = Y^-1 is a Lyapunov function of A - Bu K when
//   N(rho, v) = -(A Y + Y A' - Bu W - W' Bu' - sum_j v_j dY/drho_j + 2 alpha Y) > 0
// at every parameter value and rate vertex v (the synthesis LMI of
// state_feedback_lmi.h with W fixed by the node gains). In the variables
// Y_c the condition is an LMI, whereas K(rho) interpolated linearly is not
// even convex: two stable node loops can have an unstable average (§5.1 of
// the lesson; Shorten & Narendra's pair A, A' with no common Lyapunov
// function). The idea is the change of variables of LPV synthesis (Apkarian
// & Adams, "Advanced gain-scheduling techniques for uncertain systems",
// IEEE TCST 6, 1998) applied to given node controllers. With equal Y_c,
// K(rho) is the plain multilinear interpolation of the K_c: the
// interpolation differs from it only where Y has to vary.
//
// Y is piecewise multilinear, so dY/drho_j is constant in rho_j within a
// cell and jumps at the nodes; V = x' Y^-1 x is continuous and piecewise
// smooth, and it decreases along every admissible schedule when the
// condition holds in every closed cell with that cell's derivative (on a
// node where rho stays, rho' = 0 and both cells' conditions hold). The
// condition is imposed at a lattice of samples in every cell (both ends
// included), so it is a sampled condition, not one over the whole cell;
// what the runtime finally runs is certified over the whole set separately
// (gain_interpolation.h).
#ifndef LPV_SYNTHESIS_INTERPOLATION_LMI_H_
#define LPV_SYNTHESIS_INTERPOLATION_LMI_H_

#include <Eigen/Core>
#include <vector>

#include "lpv/analysis/lyapunov_lmi.h"
#include "lpv/analysis/matrix_function.h"
#include "lpv/lmi/lmi_problem.h"
#include "lpv/model/grid.h"

namespace lpv {

/// Multilinear hat weights of a grid inside one cell.
struct CellWeights {
  std::vector<std::size_t> nodes;        ///< flat grid indices of the cell's corners
  Eigen::VectorXd w;                     ///< w_c(rho), non-negative, summing to 1
  std::vector<Eigen::VectorXd> gradient; ///< gradient[c](j) = d w_c / d rho_j in this cell
};

/// The weights of the cell whose lower corner has multi-index `lower` (one
/// entry per axis; lower[j] + 1 < extent(j) for an axis with more than one
/// point, 0 for a one-point axis, whose weight is 1 and derivative 0) at
/// `rho` (inside the cell or on its boundary; not clamped).
/// std::invalid_argument for a wrong size or index.
CellWeights NodalWeights(const RectilinearGrid& grid, const std::vector<std::size_t>& lower, const Eigen::VectorXd& rho);

/// The lower corners of every cell of the grid (first axis slowest).
std::vector<std::vector<std::size_t>> GridCells(const RectilinearGrid& grid);

/// Sample points of a cell: `intervals` + 1 equally spaced values per axis
/// with more than one point (both ends included), product, first axis
/// slowest. With a box (box_lo, box_hi: one bound per axis, containing the
/// grid; empty: none), cells at the grid's edge also reach out to the box
/// (`intervals` more values on each side where the box is wider), and a
/// one-point axis spans the box. std::invalid_argument for a wrong size or
/// index.
std::vector<Eigen::VectorXd> CellSamples(const RectilinearGrid& grid, const std::vector<std::size_t>& lower,
                                         int intervals, const Eigen::VectorXd& box_lo = Eigen::VectorXd(),
                                         const Eigen::VectorXd& box_hi = Eigen::VectorXd());

struct InterpolationLmi {
  LmiProblem problem;
  /// One symmetric n x n variable per distinct node value of Y.
  std::vector<VariableId> Y;
  /// Per flat grid node: its index into Y (nodes along an axis in which Y
  /// may not vary share one variable).
  std::vector<std::size_t> node_variable;
  VariableId t;  ///< kMargin only
};

/// Builds the problem for A (n x n) and Bu (n x m) over the grid's
/// parameters, node gains K (grid.size() matrices m x n, first axis
/// slowest), `varies[j]` (Y may depend on axis j: its rate is bounded; an
/// axis with an unbounded rate keeps Y constant along it), the rate
/// vertices (grid.dims() entries each, zero on axes where Y does not vary)
/// and `intervals` >= 1 sample intervals per cell axis, over the box
/// (box_lo, box_hi; empty: the grid's box) with the samples of CellSamples:
/// outside the grid the runtime clamps rho, so Y and K are those of the
/// clamped point with dY/drho_j = 0 along the clamped axes, while A and Bu
/// are evaluated at rho itself.
///  - kMargin: max t s.t. I / kappa <= Y_c <= I, N >= t I at every sample
///    and rate vertex, t <= cap (t is a margin on the scale of Y <= I).
///  - kFeasibility: Y_c >= I, N >= I: homogeneous, so infeasible exactly
///    when no nodal Y makes the condition hold at the samples.
/// LMI names: "Y >= I/kappa at <node>" and "Y <= I at <node>" (kMargin),
/// "Y >= I at <node>" (kFeasibility), "interpolation
/// at <s> in cell <c>, rate <v>", "t <= cap". Throws InputError (source
/// "interpolation LMI") for size mismatches, non-finite data or options, a
/// box that does not contain the grid, or more than 200000 LMI blocks.
InterpolationLmi BuildInterpolationLmi(const MatrixFunction& A, const MatrixFunction& Bu, const RectilinearGrid& grid,
                                       const std::vector<Eigen::MatrixXd>& K, const std::vector<bool>& varies,
                                       const std::vector<Eigen::VectorXd>& rate_vertices, int intervals,
                                       const LyapunovLmiOptions& options = {},
                                       const Eigen::VectorXd& box_lo = Eigen::VectorXd(),
                                       const Eigen::VectorXd& box_hi = Eigen::VectorXd());

}  // namespace lpv

#endif  // LPV_SYNTHESIS_INTERPOLATION_LMI_H_
