// The definitions of the `lpv` commands and their options, in one place:
// each option's value name, help, range or choices, and each command's forms,
// summary and options with their defaults. The parser (option_parser.h), the
// usage line of every error, `lpv COMMAND --help`, `lpv --help` and the test
// that keeps docs/cli.md current are all derived from these definitions.
//
// An option has one range everywhere it is accepted (`--tol` is (0, 0.5] in
// `search` and in `rates`); a default is the library's (taken from the
// options struct of the workflow the command runs) and may differ between
// commands, so it is given per command.
#ifndef LPV_CLI_COMMAND_SPEC_H_
#define LPV_CLI_COMMAND_SPEC_H_

#include <string>
#include <vector>

namespace lpv::cli {

/// One option of the catalogue shared by all commands.
struct OptionSpec {
  enum class Kind { kFlag, kText, kNumber, kInteger };
  std::string name;        ///< with the leading "--", e.g. "--tol"
  Kind kind = Kind::kText;
  std::string value_name;  ///< e.g. "T"; empty for a flag
  std::string help;        ///< what it means, with units
  double min = 0.0;        ///< kNumber, kInteger: the accepted range [min, max]
  double max = 0.0;
  bool min_open = false;   ///< kNumber: (min, max] instead of [min, max]
  std::vector<std::string> choices;  ///< kText: the accepted values, when fixed
};

/// An option as one command accepts it.
struct CommandOption {
  std::string name;          ///< an OptionSpec name
  std::string help;          ///< the command's own meaning; empty: the catalogue's
  std::string default_text;  ///< shown in the help; empty when there is none
};

/// One command of the `lpv` program.
struct CommandSpec {
  std::string name;                  ///< e.g. "certify"
  std::vector<std::string> forms;    ///< synopses after "lpv NAME", e.g. "FILE [options]"
  std::string summary;               ///< what it does (one paragraph)
  std::vector<CommandOption> options;

  /// Whether the command accepts the option `name` ("--tol").
  bool Accepts(const std::string& name) const;
  /// The command's entry for `name`; throws std::logic_error when it has none.
  const CommandOption& Entry(const std::string& name) const;
};

/// Every command, in the order of `lpv --help`.
const std::vector<CommandSpec>& Commands();
/// The command named `name`, or nullptr.
const CommandSpec* FindCommand(const std::string& name);
/// The command named `name`; throws std::logic_error when there is none (a
/// programming error: every command's code names its own definition).
const CommandSpec& Command(const std::string& name);
/// The catalogue entry of option `name`; throws std::logic_error if unknown.
const OptionSpec& Option(const std::string& name);

/// "usage: lpv NAME FORM1\n       lpv NAME FORM2 ..." (see `lpv NAME --help`).
std::string UsageText(const CommandSpec& command);
/// The whole help of one command: usage, summary, every option with its
/// value, range or choices and default.
std::string HelpText(const CommandSpec& command);
/// `lpv --help`: every command's forms and summary, global options, exit statuses.
std::string GlobalHelpText();
/// docs/cli.md's command reference (`lpv help --markdown`): per command its
/// forms, summary and a table of its options; the test of docs/cli.md checks
/// that the file holds exactly this text.
std::string MarkdownReference();
/// The range or choices of an option as the help and the errors state them,
/// e.g. "(0, 0.5]", "1..8", "ipopt|csdp"; empty when it has none.
std::string RangeText(const OptionSpec& option);

}  // namespace lpv::cli

#endif  // LPV_CLI_COMMAND_SPEC_H_
