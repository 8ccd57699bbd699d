// Internal (not installed): rejection of unknown keys in JSON objects, shared
// by the file readers (lpv-problem/1, lpv-gain-table/1, lpv-nonlinear/1,
// lpv-campaign/1) so that a misspelt key ("x_trm", "Bu ", "hld") is an error
// naming its path instead of being ignored.
#ifndef LPV_CORE_INTERNAL_JSON_KEYS_H_
#define LPV_CORE_INTERNAL_JSON_KEYS_H_

#include <set>
#include <string>

#include "lpv/core/error.h"

namespace lpv::internal {

/// Joins a field path and a key: "" + "K" -> "K", "nodes[2]" + "K" ->
/// "nodes[2].K".
inline std::string JoinJsonPath(const std::string& field, const std::string& key) {
  return field.empty() ? key : field + "." + key;
}

/// Throws InputError(source, "<field>.<key>", "unknown key (allowed: a, b,
/// ...)", "\"<key>\"") for the first key of `object` that is not in
/// `allowed`. `object` is an nlohmann::json or nlohmann::ordered_json value
/// that the caller has checked to be an object (anything else is ignored).
/// `field` is the object's path ("" for the document).
template <typename Json>
void RejectUnknownKeys(const Json& object, const std::string& source, const std::string& field,
                       const std::set<std::string>& allowed) {
  if (!object.is_object()) return;
  for (auto it = object.begin(); it != object.end(); ++it) {
    if (allowed.count(it.key()) != 0) continue;
    std::string list;
    for (const std::string& key : allowed) list += (list.empty() ? "" : ", ") + key;
    ThrowInputError(source, JoinJsonPath(field, it.key()),
                    allowed.empty() ? std::string("unknown key (this object takes no keys)")
                                    : "unknown key (allowed: " + list + ")",
                    "\"" + it.key() + "\"");
  }
}

}  // namespace lpv::internal

#endif  // LPV_CORE_INTERNAL_JSON_KEYS_H_
