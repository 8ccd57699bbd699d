#include "lpv/core/error.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace lpv {

std::string InputErrorMessage(const std::string& source, const std::string& field,
                              const std::string& problem, const std::string& value) {
  std::string message = source.empty() ? std::string("input") : source;
  if (!field.empty()) message += ": " + field;
  message += ": " + problem;
  // What a message quotes is bounded: a value may be a whole document.
  constexpr std::size_t kMaxQuoted = 200;
  if (!value.empty()) {
    message += " (got " +
               (value.size() > kMaxQuoted
                    ? value.substr(0, kMaxQuoted) + "... (" + std::to_string(value.size()) + " characters)"
                    : value) +
               ")";
  }
  return message;
}

void ThrowInputError(const std::string& source, const std::string& field,
                     const std::string& problem, const std::string& value) {
  throw InputError(InputErrorMessage(source, field, problem, value));
}

std::string FormatNumber(double value) {
  if (std::isnan(value)) return "NaN";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.17g", value);
  // Prefer the shortest representation that round-trips, but not an exponent
  // form for moderate magnitudes ("10", not "1e+01").
  const double magnitude = std::fabs(value);
  const bool exponent_ok = magnitude != 0.0 && (magnitude < 1e-4 || magnitude >= 1e16);
  for (int precision = 1; precision <= 17; ++precision) {
    char shorter[32];
    std::snprintf(shorter, sizeof(shorter), "%.*g", precision, value);
    if (!exponent_ok && std::strchr(shorter, 'e') != nullptr) continue;
    if (std::strtod(shorter, nullptr) == value) return shorter;
  }
  return buffer;
}

}  // namespace lpv
