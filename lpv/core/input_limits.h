// Limits every lpv loader applies to the numbers of its input files.
#ifndef LPV_CORE_INPUT_LIMITS_H_
#define LPV_CORE_INPUT_LIMITS_H_

namespace lpv {

/// Largest magnitude of a number in an input file (matrix entries,
/// parameter ranges, nominals, grids, rate bounds, gains, trim values,
/// constants): 1e100. The analyses multiply up to three data entries before
/// they scale anything (A'P + PA, Bu K, the bounds of the LMI objectives),
/// and 1e100^3 is still finite in double precision where 1e200 overflowed
/// inside the LMI with a message naming no file or field. A loader rejects a
/// larger number with an InputError naming the file and the field (issue 24
/// item 9). Units that need such numbers should be changed: the verdicts of
/// certify do not depend on them (problem_scaling.h).
constexpr double kMaxInputMagnitude = 1e100;

}  // namespace lpv

#endif  // LPV_CORE_INPUT_LIMITS_H_
