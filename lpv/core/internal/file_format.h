// Internal (not installed): the "format" key of every lpv document, checked
// before any other key (issue 24 item 9), so that a file of another lpv
// format is named for what it is ("this is a gain table, lpv-gain-table/1;
// give it with --table") instead of being reported by its first foreign key
// ("grid: unknown key").
#ifndef LPV_CORE_INTERNAL_FILE_FORMAT_H_
#define LPV_CORE_INTERNAL_FILE_FORMAT_H_

#include <string>

#include "lpv/core/error.h"
#include "lpv/core/internal/json_text.h"

namespace lpv::internal {

/// What an lpv format tag denotes, for messages ("a gain table"); empty for
/// a tag lpv does not know.
std::string FileFormatDescription(const std::string& format);

/// Throws the InputError for a document whose "format" is `found` where
/// `expected` was needed: the message names both, and when `found` is
/// another lpv format, what that file is and where it goes.
[[noreturn]] void ThrowWrongFileFormat(const std::string& source, const std::string& found,
                                       const std::string& expected);

/// Checks that `doc` is an object whose "format" is the string `expected`
/// (InputError, field "format", otherwise). Call it before any other key is
/// looked at. Json: nlohmann::json or nlohmann::ordered_json.
template <class Json>
void CheckFileFormat(const Json& doc, const std::string& source, const std::string& expected) {
  if (!doc.is_object()) {
    ThrowInputError(source, "",
                    "expected a JSON object at the top level (an " + expected + " document), not " +
                        std::string(doc.is_array() ? "an " : "a ") + doc.type_name(),
                    QuoteJson(doc));
  }
  const auto it = doc.find("format");
  if (it == doc.end()) ThrowInputError(source, "format", "missing required key (expected \"" + expected + "\")");
  if (!it->is_string()) {
    ThrowInputError(source, "format",
                    "expected a string, \"" + expected + "\", not " +
                        std::string(it->is_array() || it->is_object() ? "an " : "a ") + it->type_name(),
                    QuoteJson(*it));
  }
  const std::string found = it->template get<std::string>();
  if (found != expected) ThrowWrongFileFormat(source, found, expected);
}

}  // namespace lpv::internal

#endif  // LPV_CORE_INTERNAL_FILE_FORMAT_H_
