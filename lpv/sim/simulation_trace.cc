#include "lpv/sim/simulation_trace.h"

#include <cassert>

namespace lpv {

namespace {
using Index = Eigen::Index;
}  // namespace

void SimulationTrace::Resize(std::size_t samples, std::size_t n, std::size_t m, std::size_t p,
                             std::size_t d, std::size_t gain_stride) {
  const auto rows = static_cast<Index>(samples);
  time.resize(rows);
  reference.resize(rows, static_cast<Index>(p));
  state.resize(rows, static_cast<Index>(n));
  tracking_error.resize(rows, static_cast<Index>(p));
  control.resize(rows, static_cast<Index>(m));
  control_unsaturated.resize(rows, static_cast<Index>(m));
  schedule_raw.resize(rows, static_cast<Index>(d));
  schedule_filtered.resize(rows, static_cast<Index>(d));
  gains.resize(rows, static_cast<Index>(gain_stride));
  controller_flags.resize(samples);
  conditioner_flags.resize(samples);
}

void SimulationTrace::Truncate(std::size_t samples) {
  assert(samples <= this->samples());
  const auto rows = static_cast<Index>(samples);
  time.conservativeResize(rows);
  for (TraceMatrix* m : {&reference, &state, &tracking_error, &control, &control_unsaturated,
                         &schedule_raw, &schedule_filtered, &gains}) {
    m->conservativeResize(rows, m->cols());
  }
  controller_flags.resize(samples);
  conditioner_flags.resize(samples);
}

}  // namespace lpv
