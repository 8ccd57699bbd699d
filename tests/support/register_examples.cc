// Every test program registers the example plants before main(), as the
// `lpv` program does at its start (examples/lesson/lesson_registration.h):
// tests load lesson campaigns through the library.
#include "examples/lesson/lesson_registration.h"

namespace {

const bool kRegistered = [] {
  lpv::lesson::RegisterLesson();
  return true;
}();

}  // namespace
