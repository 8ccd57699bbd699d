// The lesson's loop as a plant registered with the library (issue 25 item
// 2): the library names no built-in plant, so a program that wants
// campaigns of scenario "lesson" (lpv-campaign/1) and the time signals
// "lesson_schedule" and "lesson_reference" calls RegisterLesson() once
// before loading campaigns. The `lpv` program does so at start.
#ifndef LPV_EXAMPLES_LESSON_LESSON_REGISTRATION_H_
#define LPV_EXAMPLES_LESSON_LESSON_REGISTRATION_H_

namespace lpv::lesson {

/// Registers the lesson's campaign plant (campaign_plant.h: 2 states,
/// |u| <= 8, the §4.1 node design at the campaign's nodes, uncertainty
/// factors a, b, g) and its schedule and reference signals
/// (time_signal.h). Idempotent and thread-safe; throws nothing.
void RegisterLesson();

}  // namespace lpv::lesson

#endif  // LPV_EXAMPLES_LESSON_LESSON_REGISTRATION_H_
