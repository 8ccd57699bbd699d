// State-feedback synthesis on a polytopic model (issue 6 item 1): A(alpha) =
// sum_i alpha_i A_i and Bu(alpha) = sum_i alpha_i Bu_i (or a constant Bu)
// over the unit simplex, scheduled on the weights alpha with vertex gains,
// u = -K(alpha) x, K(alpha) = sum_i alpha_i K_i (docs/formats.md: "K
// per vertex for a polytope"). With a constant Y and W(alpha) = sum_i alpha_i W_i,
// K_i = W_i Y^-1, and P = Y^-1 (quadratic stability of the scheduled loop,
// any rate of alpha):
//   M(alpha) = sum_ij alpha_i alpha_j N_ij < 0,
//   N_ij = A_i Y + Y A_i' - Bu_i W_j - W_j' Bu_i' + 2 a Y,
// homogeneous of degree 2 in alpha. It is required through Polya's
// relaxation of order d (as in simplex_lyapunov.h; Oliveira & Peres,
// Systems & Control Letters 55, 2006; for d = 0 these are the conditions
// N_ii < 0 and N_ij + N_ji < 0, i < j): every coefficient of (sum alpha)^d M(alpha), divided by its multinomial
// weight, negative definite, which proves M(alpha) < 0 on the whole simplex.
// With a constant Bu, M is affine in alpha and d = 0 is exact.
//
// The design is the margin form (max t with I <= Y <= kappa I, every
// coefficient <= -t I, the effort bound at every vertex); when it gives no
// verified point, the homogeneous feasibility form; when that fails too,
// the vertex conditions N_ii < 0 alone (necessary for the class) decide
// infeasibility, and otherwise the verdict is unknown (a higher Polya order
// may succeed).
//
// Verified independently of the solver: the Polya coefficients recomputed
// in the P = Y^-1 coordinates from the numbers K_i (no solver involved),
// (A_i - Bu_i K_j)' P + P (A_i - Bu_i K_j) + 2 a P, by eigenvalues; a dense
// frozen check of A(alpha) - Bu(alpha) K(alpha) on a simplex lattice; and,
// with a constant Bu, CertifyPolytope of the closed-loop polytope A_i - Bu
// K_i with the constant class (a certificate of its own, from a new LMI).
#ifndef LPV_SYNTHESIS_POLYTOPIC_SYNTHESIS_H_
#define LPV_SYNTHESIS_POLYTOPIC_SYNTHESIS_H_

#include "lpv/lmi/lmi_solver.h"
#include "lpv/model/lpv_model.h"
#include "lpv/synthesis/synthesis.h"

namespace lpv {

/// Synthesis for a polytopic model with Bu (SynthesizeModel calls it). The
/// report's nodes are the vertices (unit vectors alpha = e_i), K the vertex
/// gains; no gain table (the runtime's tables are rectilinear); dense is
/// the lattice check; closed_loop the independent certificate (kWholeSetPolya
/// from the coefficient check, or CertifyPolytope's with a constant Bu);
/// verdict feasible only when every independent check passes. Throws
/// InputError for a model that is not polytopic or has no Bu, a class other
/// than constant, a pole region, an L2 design or a tracked output (not
/// implemented on polytopes), or invalid options.
SynthesisReport SynthesizePolytope(const LpvModel& model, LmiSolver& solver, const SynthesisOptions& options);

}  // namespace lpv

#endif  // LPV_SYNTHESIS_POLYTOPIC_SYNTHESIS_H_
