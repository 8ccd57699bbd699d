#include "lpv/core/internal/json_text.h"

#include <set>
#include <utility>
#include <vector>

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

// Where the parser is, so that a number overflowing a double and a
// duplicate key are reported with their field path ("A.affine.rho[1][0]").
class PathTracker {
 public:
  explicit PathTracker(std::string source) : source_(std::move(source)) {}

  template <typename Json>
  bool OnEvent(nlohmann::json::parse_event_t event, const Json& parsed) {
    using Event = nlohmann::json::parse_event_t;
    switch (event) {
      case Event::object_start:
        frames_.push_back(Frame{false, 0, "", {}});
        break;
      case Event::array_start:
        frames_.push_back(Frame{true, 0, "", {}});
        break;
      case Event::key: {
        Frame& top = frames_.back();
        top.key = parsed.template get<std::string>();
        if (!top.keys.insert(top.key).second) {
          ThrowInputError(source_, Path(), "duplicate key in a JSON object", "\"" + top.key + "\"");
        }
        break;
      }
      case Event::value:
        ElementDone();
        break;
      case Event::object_end:
      case Event::array_end:
        frames_.pop_back();
        ElementDone();
        break;
    }
    return true;
  }

  /// Path of the value being parsed ("A.affine.rho[1][0]").
  std::string Path() const {
    std::string path;
    for (const Frame& f : frames_) {
      if (f.is_array) {
        path += "[" + std::to_string(f.index) + "]";
      } else if (!f.key.empty()) {
        path += (path.empty() ? "" : ".") + f.key;
      }
    }
    return path;
  }

 private:
  struct Frame {
    bool is_array;
    std::size_t index;
    std::string key;
    std::set<std::string> keys;
  };
  void ElementDone() {
    if (!frames_.empty() && frames_.back().is_array) ++frames_.back().index;
  }
  std::string source_;
  std::vector<Frame> frames_;
};

template <typename Json>
Json Parse(const std::string& text, const std::string& source) {
  CheckJsonDepth(text, source);
  PathTracker tracker(source);
  typename Json::parser_callback_t callback = [&tracker](int /*depth*/, nlohmann::json::parse_event_t event,
                                                         Json& parsed) { return tracker.OnEvent(event, parsed); };
  try {
    return Json::parse(text, callback);
  } catch (const nlohmann::json::parse_error& e) {
    ThrowInputError(source, tracker.Path(), "invalid JSON: " + StripExceptionPrefix(e.what()));
  } catch (const nlohmann::json::out_of_range& e) {
    // 406: a number literal that overflows a double.
    const std::string what = e.what();
    std::string literal;
    const std::size_t open = what.find("parsing '");
    if (open != std::string::npos) {
      literal = what.substr(open + 9);
      if (!literal.empty() && literal.back() == '\'') literal.pop_back();
    }
    ThrowInputError(source, tracker.Path(),
                    e.id == 406 ? "number is out of the range of a double (not finite)"
                                : "invalid JSON: " + StripExceptionPrefix(what),
                    literal);
  } catch (const nlohmann::json::exception& e) {
    ThrowInputError(source, tracker.Path(), "invalid JSON: " + StripExceptionPrefix(e.what()));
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
