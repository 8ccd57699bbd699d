#include "lpv/core/internal/json_text.h"

#include "lpv/core/error.h"

namespace lpv::internal {

namespace {

// Where the depth first exceeds `limit` (npos when it never does).
std::size_t OffsetBeyond(const std::string& text, int limit, int* deepest) {
  int depth = 0;
  *deepest = 0;
  bool in_string = false, escaped = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (escaped) {
        escaped = false;
      } else if (c == '\\') {
        escaped = true;
      } else if (c == '"') {
        in_string = false;
      }
      continue;
    }
    if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      ++depth;
      if (depth > *deepest) *deepest = depth;
      if (depth > limit) return i;
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return std::string::npos;
}

std::string StripExceptionPrefix(const std::string& what) {
  // "[json.exception.parse_error.101] parse error at ..." -> "parse error at ..."
  const std::size_t close = what.find("] ");
  return (what.rfind("[json.exception.", 0) == 0 && close != std::string::npos) ? what.substr(close + 2) : what;
}

template <typename Json>
Json Parse(const std::string& text, const std::string& source) {
  CheckJsonDepth(text, source);
  try {
    return Json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    ThrowInputError(source, "", "invalid JSON: " + StripExceptionPrefix(e.what()));
  }
}

template <typename Json>
std::string Quote(const Json& value, std::size_t max_chars) {
  std::string text = value.dump();
  if (text.size() > max_chars) text = text.substr(0, max_chars) + "... (" + std::to_string(text.size()) + " characters)";
  return text;
}

}  // namespace

int JsonDepth(const std::string& text, int limit) {
  int deepest = 0;
  OffsetBeyond(text, limit, &deepest);
  return deepest;
}

void CheckJsonDepth(const std::string& text, const std::string& source) {
  int deepest = 0;
  const std::size_t at = OffsetBeyond(text, kMaxJsonDepth, &deepest);
  if (at != std::string::npos) {
    ThrowInputError(source, "", "JSON nested deeper than " + std::to_string(kMaxJsonDepth) +
                                    " levels (at byte " + std::to_string(at) + "); no lpv format needs more than 6");
  }
}

nlohmann::json ParseJsonText(const std::string& text, const std::string& source) {
  return Parse<nlohmann::json>(text, source);
}

nlohmann::ordered_json ParseOrderedJsonText(const std::string& text, const std::string& source) {
  return Parse<nlohmann::ordered_json>(text, source);
}

std::string QuoteJson(const nlohmann::json& value, std::size_t max_chars) { return Quote(value, max_chars); }
std::string QuoteJson(const nlohmann::ordered_json& value, std::size_t max_chars) { return Quote(value, max_chars); }

}  // namespace lpv::internal
