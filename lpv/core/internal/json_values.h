// Internal (not installed): typed reading of the values of a parsed JSON
// document, shared by the loaders (lpv-campaign/1, lpv-campaign-results/1,
// lpv-gain-table/1, lpv-evidence/1) so that a value of the wrong type or
// range is an InputError naming the file, the field and the value instead
// of an nlohmann exception ("type_error.302", "out_of_range.403"), which
// `lpv` reported as an internal error (exit status 1).
//
// Json is nlohmann::json or nlohmann::ordered_json. `field` is the value's
// path ("transitions[0].name", "settings.max_cells").
#ifndef LPV_CORE_INTERNAL_JSON_VALUES_H_
#define LPV_CORE_INTERNAL_JSON_VALUES_H_

#include <cmath>
#include <cstdint>
#include <string>

#include "lpv/core/error.h"
#include "lpv/core/input_limits.h"
#include "lpv/core/internal/json_keys.h"
#include "lpv/core/internal/json_text.h"

namespace lpv::internal {

/// "a string", "a number", "a boolean", "null", "a JSON list", "a JSON
/// object": what a value is, for messages.
template <typename Json>
std::string JsonKind(const Json& value) {
  if (value.is_string()) return "a string";
  if (value.is_number()) return "a number";
  if (value.is_boolean()) return "a boolean";
  if (value.is_null()) return "null";
  if (value.is_array()) return "a JSON list";
  if (value.is_object()) return "a JSON object";
  return value.type_name();
}

/// object[key]; InputError "<field>.<key>: missing required key" when absent
/// (`object` must be an object: check it with RequireObject first).
template <typename Json>
const Json& RequireKey(const Json& object, const std::string& key, const std::string& source,
                       const std::string& field) {
  const auto it = object.find(key);
  if (it == object.end()) ThrowInputError(source, JoinJsonPath(field, key), "missing required key");
  return *it;
}

/// `value` if it is an object; InputError "expected a JSON object, not ..." otherwise.
template <typename Json>
const Json& RequireObject(const Json& value, const std::string& source, const std::string& field) {
  if (!value.is_object()) {
    ThrowInputError(source, field, "expected a JSON object, not " + JsonKind(value), QuoteJson(value));
  }
  return value;
}

/// `value` if it is a list; InputError "expected a JSON list, not ..." otherwise.
template <typename Json>
const Json& RequireList(const Json& value, const std::string& source, const std::string& field) {
  if (!value.is_array()) {
    ThrowInputError(source, field, "expected a JSON list, not " + JsonKind(value), QuoteJson(value));
  }
  return value;
}

/// The string `value`; InputError "expected a string, not ..." otherwise.
template <typename Json>
std::string ReadString(const Json& value, const std::string& source, const std::string& field) {
  if (!value.is_string()) {
    ThrowInputError(source, field, "expected a string, not " + JsonKind(value), QuoteJson(value));
  }
  return value.template get<std::string>();
}

/// The boolean `value`; InputError "expected a boolean (true or false), not ..." otherwise.
template <typename Json>
bool ReadBool(const Json& value, const std::string& source, const std::string& field) {
  if (!value.is_boolean()) {
    ThrowInputError(source, field, "expected a boolean (true or false), not " + JsonKind(value), QuoteJson(value));
  }
  return value.template get<bool>();
}

/// The number `value`, of magnitude at most kMaxInputMagnitude (1e100,
/// lpv/core/input_limits.h); InputError "expected a number, not ..." for any
/// other type (a boolean is not a number) and "magnitude above 1e+100 (change
/// the units)" beyond the limit. A parsed JSON number is always finite (the
/// parser refuses 1e999).
template <typename Json>
double ReadNumber(const Json& value, const std::string& source, const std::string& field) {
  if (!value.is_number()) {
    ThrowInputError(source, field, "expected a number, not " + JsonKind(value), QuoteJson(value));
  }
  const double v = value.template get<double>();
  if (!std::isfinite(v)) ThrowInputError(source, field, "number is not finite", FormatNumber(v));
  if (std::abs(v) > kMaxInputMagnitude) {
    ThrowInputError(source, field, "magnitude above " + FormatNumber(kMaxInputMagnitude) + " (change the units)",
                    FormatNumber(v));
  }
  return v;
}

/// The integer `value` in [min, max] (|min|, |max| <= 2^53, where doubles
/// are still exact). A number with a zero fraction part (2.0, 1e3) is an
/// integer, as in JSON Schema; 2.5, a string or a boolean is not. InputError
/// "expected an integer in MIN..MAX" (with "not a string" etc. for another
/// type) otherwise.
template <typename Json>
std::int64_t ReadInteger(const Json& value, const std::string& source, const std::string& field, std::int64_t min,
                         std::int64_t max) {
  const std::string wanted = "expected an integer in " + std::to_string(min) + ".." + std::to_string(max);
  if (!value.is_number()) ThrowInputError(source, field, wanted + ", not " + JsonKind(value), QuoteJson(value));
  if (value.is_number_unsigned()) {
    const std::uint64_t u = value.template get<std::uint64_t>();
    if (max < 0 || u > static_cast<std::uint64_t>(max) || static_cast<std::int64_t>(u) < min) {
      ThrowInputError(source, field, wanted, QuoteJson(value));
    }
    return static_cast<std::int64_t>(u);
  }
  if (value.is_number_integer()) {
    const std::int64_t i = value.template get<std::int64_t>();
    if (i < min || i > max) ThrowInputError(source, field, wanted, QuoteJson(value));
    return i;
  }
  const double d = value.template get<double>();
  if (!(d == std::floor(d)) || d < static_cast<double>(min) || d > static_cast<double>(max)) {
    ThrowInputError(source, field, wanted, QuoteJson(value));
  }
  return static_cast<std::int64_t>(d);
}

}  // namespace lpv::internal

#endif  // LPV_CORE_INTERNAL_JSON_VALUES_H_
