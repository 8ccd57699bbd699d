// The continuous Lyapunov equation A'X + XA + Q = 0 (Bartels and Stewart,
// "Solution of the matrix equation AX + XB = C", CACM 15(9), 1972): a real
// Schur form A = U T U', the quasi-triangular equation T'Y + YT = -U'QU
// solved block by block (1 x 1 and 2 x 2 diagonal blocks), X = U Y U'.
// O(n^3), so that a constant (LTI) A of any size is decided without an SDP:
// A is Hurwitz exactly when X > 0 for some (every) Q > 0 (Lyapunov's
// theorem), and the computed X is then a Lyapunov matrix to be verified like
// any other (lpv/lmi/definiteness.h).
#ifndef LPV_ANALYSIS_LYAPUNOV_EQUATION_H_
#define LPV_ANALYSIS_LYAPUNOV_EQUATION_H_

#include <Eigen/Core>
#include <optional>

namespace lpv {

/// X with A'X + XA + Q = 0 (A n x n, Q n x n symmetric; X symmetrised), or
/// nullopt when the equation is singular to working precision (A has
/// eigenvalues lambda_i + lambda_j ~ 0, e.g. on the imaginary axis) or the
/// Schur decomposition fails. std::invalid_argument for wrong sizes or
/// non-finite data.
std::optional<Eigen::MatrixXd> SolveLyapunov(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Q);

}  // namespace lpv

#endif  // LPV_ANALYSIS_LYAPUNOV_EQUATION_H_
