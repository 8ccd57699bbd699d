// Reading numbers out of other programs' text output in tests.
#ifndef LPV_TESTS_SUPPORT_NUMBER_AFTER_H_
#define LPV_TESTS_SUPPORT_NUMBER_AFTER_H_

#include <cstdlib>
#include <optional>
#include <string>

namespace lpv::testing {

/// The number (strtod syntax, leading blanks skipped) right after the first
/// occurrence of `key` in `text`; nullopt when `key` is absent or no number
/// follows.
inline std::optional<double> NumberAfter(const std::string& text, const std::string& key) {
  const std::size_t at = text.find(key);
  if (at == std::string::npos) return std::nullopt;
  const char* start = text.c_str() + at + key.size();
  char* end = nullptr;
  const double value = std::strtod(start, &end);
  if (end == start) return std::nullopt;
  return value;
}

}  // namespace lpv::testing

#endif  // LPV_TESTS_SUPPORT_NUMBER_AFTER_H_
