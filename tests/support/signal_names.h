// Test helper: a SignalList of the given names with empty units.
#ifndef LPV_TESTS_SUPPORT_SIGNAL_NAMES_H_
#define LPV_TESTS_SUPPORT_SIGNAL_NAMES_H_

#include <initializer_list>
#include <vector>

#include "lpv/model/signal.h"

namespace lpv::testing_support {

inline SignalList Names(std::initializer_list<const char*> names) {
  std::vector<Signal> signals;
  for (const char* name : names) signals.push_back({name, ""});
  return SignalList(signals, "test signals");
}

}  // namespace lpv::testing_support

#endif  // LPV_TESTS_SUPPORT_SIGNAL_NAMES_H_
