// The lesson's loop as a plant registered with the library: the library
// names no built-in plant, so a program that wants `lesson` as a plant name
// (lpv/plant/registered_plant.h: certify, rates, falsify, synthesize,
// simulate, evidence packages), campaigns of scenario "lesson"
// (lpv-campaign/1) and the time signals "lesson_schedule" and
// "lesson_reference" calls RegisterLesson() once before using them. The
// `lpv` program does so at start.
#ifndef LPV_EXAMPLES_LESSON_LESSON_REGISTRATION_H_
#define LPV_EXAMPLES_LESSON_LESSON_REGISTRATION_H_

namespace lpv::lesson {

/// Registers the lesson's plant (2 states position and rate, rho in [0, 1]
/// at |rho'| <= 0.9, the §4.1 pole-placement design at any nodes, the
/// nonlinear axis with |u| <= 8, the §10 scenario), its campaign part
/// (uncertainty factors a, b, g) and its schedule and reference signals
/// (time_signal.h). Idempotent and thread-safe; throws nothing.
void RegisterLesson();

}  // namespace lpv::lesson

#endif  // LPV_EXAMPLES_LESSON_LESSON_REGISTRATION_H_
