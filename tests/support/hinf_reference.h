// Reference values for induced-L2 (H-infinity) tests, by methods independent
// of the LMIs under test: Hamiltonian-matrix bisections.
#ifndef LPV_TESTS_SUPPORT_HINF_REFERENCE_H_
#define LPV_TESTS_SUPPORT_HINF_REFERENCE_H_

#include <Eigen/Core>

namespace lpv::testing {

/// ||C (sI - A)^-1 B||_inf of a Hurwitz A (D = 0), by bisection on gamma:
/// gamma > the norm exactly when [[A, B B' / gamma^2], [-C' C, -A']] has no
/// eigenvalue on the imaginary axis (Boyd, Balakrishnan & Kabamba, Math.
/// Control Signals Systems 2, 1989). Relative accuracy 1e-10.
double HinfNorm(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& C);

/// The optimal H-infinity bound over static state feedbacks u = -K x of
/// x' = A x + B1 w + B2 u, z = [C1 x; u], by bisection on the Riccati
/// condition of Doyle, Glover, Khargonekar & Francis ("State-space
/// solutions to standard H2 and H-infinity control problems", IEEE TAC
/// 34(8), 1989, the full-information/state-feedback case): a K with
/// ||T_zw||_inf < gamma exists exactly when the Hamiltonian
/// [[A, B1 B1'/gamma^2 - B2 B2'], [-C1' C1, -A']] has no imaginary-axis
/// eigenvalue and its stable subspace gives X = X2 X1^-1 >= 0. Needs
/// (A, B2) stabilisable and (C1, A) without unobservable modes on the
/// imaginary axis. Relative accuracy 1e-9.
double StateFeedbackHinfOptimum(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B1, const Eigen::MatrixXd& B2,
                                const Eigen::MatrixXd& C1);

}  // namespace lpv::testing

#endif  // LPV_TESTS_SUPPORT_HINF_REFERENCE_H_
