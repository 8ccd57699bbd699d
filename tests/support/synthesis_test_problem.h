// The benchmark's synthesis LMI (bench/lmi/lmi_compare_tool, kind
// `synthesis`), shared by the tool and the backend tests.
#ifndef LPV_TESTS_SUPPORT_SYNTHESIS_TEST_PROBLEM_H_
#define LPV_TESTS_SUPPORT_SYNTHESIS_TEST_PROBLEM_H_

#include <cstdint>
#include <memory>

#include "lpv/synthesis/state_feedback_lmi.h"

namespace lpv::testing {

/// The LMI of lpv synthesize (lpv/synthesis/state_feedback_lmi.h) for an
/// open-loop unstable A(rho) = A0 + rho A1 (spectral abscissa of A0 +0.5,
/// |A1| ~ 0.3), rho in [-1, 1] at `points` equally spaced samples,
/// |rho'| <= 1, Bu random n x max(1, n/4), Y and W affine in rho, effort
/// bound 10 (||K|| <= 10 at the samples): max t s.t. I <= Y <= kappa I,
/// [[100 I, W], [W', Y]] >= 0, N(rho, v) >= t I at both rate vertices
/// (5 points + 1 LMIs, the sampled ones with LmiRole::kSampled).
/// Deterministic in `seed`. n >= 1, points >= 1.
std::unique_ptr<StateFeedbackLmi> MakeSynthesisBenchProblem(int n, int points, std::uint32_t seed,
                                                            double kappa = 100.0);

}  // namespace lpv::testing

#endif  // LPV_TESTS_SUPPORT_SYNTHESIS_TEST_PROBLEM_H_
