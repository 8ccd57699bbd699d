// Error types of the lpv library.
//
// Convention (docs/design.md): bad input throws InputError whose message names the
// source (file or object), the field and the offending value; numerical
// outcomes are statuses, never exceptions; internal invariants assert.
#ifndef LPV_CORE_ERROR_H_
#define LPV_CORE_ERROR_H_

#include <stdexcept>
#include <string>

namespace lpv {

/// Thrown for malformed user input: files, options, model or table data.
/// The message has the form "<source>: <field>: <what is wrong> (got <value>)".
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Builds the canonical InputError message. `source` is a file name or an
/// object description ("gain table 'pitch' v3"), `field` a JSON-pointer-like
/// path ("parameters[0].grid[2]"), `problem` the rule broken, `value` the
/// offending value as text (may be empty).
std::string InputErrorMessage(const std::string& source, const std::string& field,
                              const std::string& problem, const std::string& value = "");

/// Throws InputError with InputErrorMessage(source, field, problem, value).
[[noreturn]] void ThrowInputError(const std::string& source, const std::string& field,
                                  const std::string& problem, const std::string& value = "");

/// Formats a double with enough digits to round-trip (for error messages).
std::string FormatNumber(double value);

}  // namespace lpv

#endif  // LPV_CORE_ERROR_H_
