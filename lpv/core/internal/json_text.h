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

/// CheckJsonDepth, then nlohmann's parser; every lpv loader reads its text
/// through these. Throws InputError with source `source` and the field path
/// of the value being parsed ("A.affine.rho[1][0]", "" at the top level):
/// "invalid JSON: <what and where>" for a syntax error, "number is out of the
/// range of a double (not finite) (got 1e999)" for a literal that overflows,
/// and "duplicate key in a JSON object (got "A")" for a key given twice in an
/// object (RFC 8259 leaves its meaning open; nlohmann keeps the last value,
/// which would silently drop the first).
nlohmann::json ParseJsonText(const std::string& text, const std::string& source);
nlohmann::ordered_json ParseOrderedJsonText(const std::string& text, const std::string& source);

/// A value quoted for a message: its JSON text cut to at most `max_chars`
/// characters ("..." and the full length appended when cut).
std::string QuoteJson(const nlohmann::json& value, std::size_t max_chars = 80);
std::string QuoteJson(const nlohmann::ordered_json& value, std::size_t max_chars = 80);

}  // namespace lpv::internal

#endif  // LPV_CORE_INTERNAL_JSON_TEXT_H_
