#include "lpv/cli/number_parsing.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>

namespace lpv::cli {

std::optional<double> ParseFiniteNumber(const std::string& text) {
  const char* begin = text.c_str();
  char* end = nullptr;
  errno = 0;
  const double value = std::strtod(begin, &end);
  if (text.empty() || end == begin || *end != '\0' || errno == ERANGE || !std::isfinite(value)) {
    return std::nullopt;
  }
  return value;
}

}  // namespace lpv::cli
