#include "lpv/analysis/certify_options.h"

#include <cmath>
#include <string>

#include "lpv/core/error.h"

namespace lpv {

namespace {

constexpr const char* kSource = "certify options";

}  // namespace

void CheckLmiSize(double scalars, const std::string& what, long max_scalars) {
  if (scalars <= static_cast<double>(max_scalars)) return;
  ThrowInputError("certify", "size",
                  "the LMI of the " + what + " has " + FormatNumber(std::round(scalars)) +
                      " decision scalars, above the limit " + std::to_string(max_scalars) +
                      " (the solver's dense Newton systems grow like its cube: measured 8 s at 820, 70 s at 1830; "
                      "about an hour at 7000): reduce the model (fewer states or a lower class), or raise the limit "
                      "(--max-scalars); a constant A of any size is decided by the Lyapunov equation");
}

VerdictOptions StabilityVerdictOptions() {
  VerdictOptions options;
  options.min_certified_radius = kStabilityResolution;
  return options;
}

void CertifyOptions::Check() const {
  if (!(decay_rate >= 0.0) || !std::isfinite(decay_rate)) {
    ThrowInputError(kSource, "decay_rate", "must be finite and >= 0 [1/s]", FormatNumber(decay_rate));
  }
  if (!(condition_bound > 1.0) || !std::isfinite(condition_bound)) {
    ThrowInputError(kSource, "condition_bound", "must be finite and > 1", FormatNumber(condition_bound));
  }
  if (min_axis_samples < 2) {
    ThrowInputError(kSource, "min_axis_samples", "must be >= 2", std::to_string(min_axis_samples));
  }
  if (max_rounds < 1) ThrowInputError(kSource, "max_rounds", "must be >= 1", std::to_string(max_rounds));
  if (max_lmi_scalars < 1) ThrowInputError(kSource, "max_lmi_scalars", "must be >= 1", std::to_string(max_lmi_scalars));
  if (polya_order < 0 || polya_order > 12) {
    ThrowInputError(kSource, "polya_order", "must be an integer in 0..12", std::to_string(polya_order));
  }
  if (whole_set.max_cells < 1 || whole_set.max_violations < 1 ||
      !(whole_set.margin_fraction >= 0.0 && whole_set.margin_fraction < 1.0)) {
    ThrowInputError(kSource, "whole_set", "max_cells and max_violations must be >= 1, margin_fraction in [0, 1)");
  }
  if (frozen.subdivisions < 1 || frozen.max_points < 1) {
    ThrowInputError(kSource, "frozen", "subdivisions and max_points must be >= 1");
  }
  CheckSolveOptions(solve, kSource);
}

}  // namespace lpv
