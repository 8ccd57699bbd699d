// Internal (not installed): the one way lpv's loaders turn text into JSON
// (issue 24 item 4). nlohmann::json parses and serialises recursively, so a
// document nested 100000 deep overflowed the stack (SIGSEGV in `lpv
// validate`, in `lpv certify`, and while an error message dumped the whole
// value). Every loader checks the nesting first, without recursion, and
// refuses documents deeper than kMaxJsonDepth; error messages quote at most
// a bounded number of characters (InputErrorMessage truncates, QuoteJson
// does too).
#ifndef LPV_CORE_INTERNAL_JSON_TEXT_H_
#define LPV_CORE_INTERNAL_JSON_TEXT_H_

#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>

namespace lpv::internal {

/// Deepest nesting of arrays and objects a document may have (the formats
/// need at most 6: a list of matrices of a polynomial term).
constexpr int kMaxJsonDepth = 64;

/// The largest nesting of arrays and objects in `text`, counted outside
/// strings (escapes honoured), without recursion; it stops counting at
/// limit + 1.
int JsonDepth(const std::string& text, int limit = kMaxJsonDepth);

/// Throws InputError (source `source`) when JsonDepth(text) exceeds
/// kMaxJsonDepth, naming the limit and the byte offset where it was passed.
void CheckJsonDepth(const std::string& text, const std::string& source);

/// CheckJsonDepth, then nlohmann's parser; a syntax error is an InputError
/// "invalid JSON: <what and where>" with source `source`.
nlohmann::json ParseJsonText(const std::string& text, const std::string& source);
nlohmann::ordered_json ParseOrderedJsonText(const std::string& text, const std::string& source);

/// A value quoted for a message: its JSON text cut to at most `max_chars`
/// characters ("..." and the full length appended when cut).
std::string QuoteJson(const nlohmann::json& value, std::size_t max_chars = 80);
std::string QuoteJson(const nlohmann::ordered_json& value, std::size_t max_chars = 80);

}  // namespace lpv::internal

#endif  // LPV_CORE_INTERNAL_JSON_TEXT_H_
