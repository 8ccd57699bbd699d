// Command-line options of the `lpv` subcommands, parsed against the
// command's definition (command_spec.h) by Boost.Program_options: positional
// arguments, flags and valued options (`--name VALUE` or `--name=VALUE`),
// each option at most once; numbers checked against the one range the
// definition gives. Errors are UsageError (exit status 2) with the usage.
#ifndef LPV_CLI_OPTION_PARSER_H_
#define LPV_CLI_OPTION_PARSER_H_

#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "lpv/cli/command_spec.h"
#include "lpv/cli/commands.h"

namespace lpv::cli {

/// The parsed arguments of one command.
class ParsedOptions {
 public:
  /// Parses `args` against `command`'s options. Throws UsageError (with the
  /// usage) for an unknown option, a repeated one, a flag given a value, a
  /// valued option without one, or a value outside an option's choices.
  ParsedOptions(const Args& args, const CommandSpec& command);

  const std::vector<std::string>& positional() const { return positional_; }
  /// Throws UsageError unless there are exactly `count` positional arguments
  /// (`names` describes them for the message, e.g. "FILE and OUT").
  void RequirePositional(std::size_t count, const std::string& names) const;
  bool Flag(const std::string& name) const { return flags_.count(name) > 0; }
  bool Has(const std::string& name) const { return values_.count(name) > 0; }
  /// The text of a valued option, if given.
  std::optional<std::string> Text(const std::string& name) const;
  /// A finite number in the option's range (command_spec.cc); UsageError
  /// when not parsable or outside it.
  std::optional<double> Number(const std::string& name) const;
  /// An integer in the option's range; UsageError otherwise.
  std::optional<long> Integer(const std::string& name) const;
  const std::string& usage() const { return usage_; }
  const CommandSpec& command() const { return *command_; }

 private:
  const CommandSpec* command_;
  std::vector<std::string> positional_;
  std::set<std::string> flags_;
  std::map<std::string, std::string> values_;
  std::string usage_;
};

}  // namespace lpv::cli

#endif  // LPV_CLI_OPTION_PARSER_H_
