// Test helper: runs a callable and returns the message of the lpv::InputError
// it throws, or "<no error>" when it throws nothing (so that a HasSubstr
// expectation on the message fails when the input was wrongly accepted).
#ifndef LPV_TESTS_SUPPORT_INPUT_ERROR_OF_H_
#define LPV_TESTS_SUPPORT_INPUT_ERROR_OF_H_

#include <functional>
#include <string>

#include "lpv/core/error.h"

namespace lpv::testing_support {

inline std::string InputErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "<no error>";
}

}  // namespace lpv::testing_support

#endif  // LPV_TESTS_SUPPORT_INPUT_ERROR_OF_H_
