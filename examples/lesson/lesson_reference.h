// A plain transcription of the lesson's own algorithm (§11, Chapter20_Lesson5):
// a struct per node, linear-scan interpolation, the lesson's RK4 step, doubles
// only, no lpv runtime code. It is the independent reference for the tests of
// the lpv runtime and the peer in the benchmark.
#ifndef LPV_EXAMPLES_LESSON_LESSON_REFERENCE_H_
#define LPV_EXAMPLES_LESSON_LESSON_REFERENCE_H_

#include <array>
#include <cstddef>
#include <vector>

namespace lpv::lesson {

/// Result of the reference loop, the lesson's printed metrics.
struct ReferenceMetrics {
  double rms_error = 0.0;     ///< sqrt(mean over samples k = 0..N of e_k^2).
  double peak_error = 0.0;    ///< max_k |e_k|.
  double peak_control = 0.0;  ///< max_k |u_k|.
  std::size_t samples = 0;    ///< N + 1.
};

/// One CSV row of the lesson: time, reference, position, rate,
/// tracking_error, control, rho_raw, rho_filtered, k1, k2, kr.
using ReferenceRow = std::array<double, 11>;

/// Runs the lesson's loop with the closed-form design at `nodes` (at least
/// two, strictly increasing; std::invalid_argument otherwise, as the lesson),
/// sample period dt and final time duration [s], N = llround(duration / dt).
/// When `trace` is not null it receives the N + 1 CSV rows.
ReferenceMetrics RunLessonReference(const std::vector<double>& nodes, double dt, double duration,
                                    std::vector<ReferenceRow>* trace = nullptr);

}  // namespace lpv::lesson

#endif  // LPV_EXAMPLES_LESSON_LESSON_REFERENCE_H_
