// An exact infeasibility certificate of the Lyapunov LMI from a frozen mode
// (issue 24 item 10: a constant unstable A was "unknown", the solver's duals
// leaving a certified radius of 3.8e9 below the 1e10 asked for).
//
// If A(rho_s) + alpha I has an eigenvalue lambda with Re(lambda) + alpha >= 0
// at a sample rho_s, with eigenvector v = a + i b, then W = Re(v v*) =
// a a' + b b' >= 0 satisfies A_s W + W A_s' = 2 Re(lambda) W, so for every
// P(rho) = sum_k phi_k(rho) P_k and every rate vertex nu_r
//   <W, A_s'P + P A_s + 2 alpha P + dP/dt(nu_r)> = 2 (Re lambda + alpha) <W, P(rho_s)>
//                                                   + <W, dP/dt(nu_r)>.
// With weights mu_r >= 0, sum mu_r = 1, sum mu_r nu_r = 0 (0 is in the box of
// rate vertices: every rate interval contains 0) the rate terms cancel, since
// dP/dt is linear in nu. Then, in the kFeasibility form of BuildLyapunovLmi
// (P(rho_s) >= I; -(...) >= 1 I):
//   Z[lyapunov at s, rate r] = mu_r W,  Z[P >= I (at s)] = 2 (Re lambda + alpha) W,
// all other Z = 0, gives r = 0 and c = -tr W (1 + 2 (Re lambda + alpha)) < 0:
// no P of the class exists. Re(lambda) + alpha >= 0 includes the marginal
// case (a centre, an integrator): the strict LMI has no solution there.
//
// The certificate is returned for CheckInfeasibilityCertificate to decide,
// like a solver's duals: it can make a true verdict pass, never a wrong one.
#ifndef LPV_ANALYSIS_FROZEN_MODE_CERTIFICATE_H_
#define LPV_ANALYSIS_FROZEN_MODE_CERTIFICATE_H_

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "lpv/analysis/lyapunov_basis.h"
#include "lpv/analysis/matrix_function.h"

namespace lpv {

/// Z for the kFeasibility problem of BuildLyapunovLmi(A, basis, samples,
/// rate_vertices) with decay rate `decay` (one matrix per LMI, in its
/// order), from the sample whose A(rho_s) has the largest Re(lambda), when
/// Re(lambda) + decay >= 0 there and rate weights mu exist; nullopt
/// otherwise (then no frozen mode excludes every P). No exceptions beyond
/// those of A.Evaluate and the basis for malformed points.
std::optional<std::vector<Eigen::MatrixXd>> FrozenModeCertificate(const MatrixFunction& A, const LyapunovBasis& basis,
                                                                  const std::vector<Eigen::VectorXd>& samples,
                                                                  const std::vector<Eigen::VectorXd>& rate_vertices,
                                                                  double decay);

}  // namespace lpv

#endif  // LPV_ANALYSIS_FROZEN_MODE_CERTIFICATE_H_
