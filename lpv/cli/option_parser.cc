#include "lpv/cli/option_parser.h"

#include <cmath>
#include <stdexcept>
#include <utility>

#include <boost/program_options.hpp>

#include "lpv/cli/number_parsing.h"
#include "lpv/core/error.h"

namespace lpv::cli {

namespace po = boost::program_options;

namespace {

constexpr const char* kPositional = "lpv-positional-arguments";

// "--tol" -> "tol" (Boost's long names carry no dashes).
std::string Bare(const std::string& name) { return name.substr(2); }

// Boost names an option as given ("--decay", sometimes "decay"): ours has "--".
std::string Dashed(const std::string& name) {
  if (name.rfind("--", 0) == 0) return name;
  if (name.rfind("-", 0) == 0) return "-" + name;
  return "--" + name;
}

const OptionSpec& Checked(const CommandSpec& command, const std::string& name, OptionSpec::Kind a,
                          OptionSpec::Kind b) {
  // A command that does not take `name` never has it set (shared readers
  // such as ParseCertifySetup ask for options some commands lack); a name
  // outside the catalogue or read as another kind is a programming error.
  const OptionSpec& o = Option(name);
  if (o.kind != a && o.kind != b) {
    throw std::logic_error("lpv " + command.name + ": " + name + " read as a kind it is not defined as");
  }
  return o;
}

}  // namespace

ParsedOptions::ParsedOptions(const Args& args, const CommandSpec& command)
    : command_(&command), usage_(UsageText(command)) {
  po::options_description description;
  for (const CommandOption& entry : command.options) {
    const OptionSpec& o = Option(entry.name);
    if (o.kind == OptionSpec::Kind::kFlag) {
      description.add_options()(Bare(o.name).c_str(), po::bool_switch());
    } else {
      description.add_options()(Bare(o.name).c_str(), po::value<std::string>());
    }
  }
  description.add_options()(kPositional, po::value<std::vector<std::string>>());
  po::positional_options_description positions;
  positions.add(kPositional, -1);
  // Long options only, never abbreviated: a value may start with '-' (a
  // negative number), and "-x" is not an option of lpv.
  const int style = po::command_line_style::allow_long | po::command_line_style::long_allow_adjacent |
                    po::command_line_style::long_allow_next;
  po::variables_map map;
  std::vector<po::option> parsed;
  try {
    parsed = po::command_line_parser(args).options(description).positional(positions).style(style).run().options;
    // Each option at most once: a repeated one would silently override the first.
    std::set<std::string> seen;
    for (const po::option& o : parsed) {
      if (o.string_key == kPositional) continue;
      if (!seen.insert(o.string_key).second) throw UsageError{Dashed(o.string_key) + " given more than once"};
    }
  } catch (const po::unknown_option& e) {
    throw UsageError{"unknown option '" + e.get_option_name() + "' (" + usage_ + ")"};
  } catch (const po::invalid_command_line_syntax& e) {
    const std::string name = Dashed(e.get_option_name());
    if (e.kind() == po::invalid_command_line_syntax::extra_parameter) {
      std::string value;
      for (const std::string& a : args) {
        if (a.rfind(name + "=", 0) == 0) value = a.substr(name.size() + 1);
      }
      throw UsageError{name + " takes no value (got '" + value + "')"};
    }
    throw UsageError{name + " needs a value (" + usage_ + ")"};
  } catch (const po::error& e) {
    throw UsageError{std::string(e.what()) + " (" + usage_ + ")"};
  }
  for (const po::option& o : parsed) {
    if (o.string_key == kPositional) {
      for (const std::string& value : o.value) {
        // "-x" is no option of lpv (and no file one means).
        if (value.size() >= 2 && value[0] == '-') {
          throw UsageError{"unknown option '" + value + "' (" + usage_ + ")"};
        }
        positional_.push_back(value);
      }
      continue;
    }
    const std::string name = Dashed(o.string_key);
    const OptionSpec& spec = Option(name);
    if (spec.kind == OptionSpec::Kind::kFlag) {
      flags_.insert(name);
      continue;
    }
    const std::string value = o.value.empty() ? std::string() : o.value.front();
    if (!spec.choices.empty()) {
      bool known = false;
      for (const std::string& c : spec.choices) known = known || c == value;
      if (!known) throw UsageError{name + " must be " + RangeText(spec) + " (got '" + value + "')"};
    }
    values_[name] = value;
  }
}

void ParsedOptions::RequirePositional(std::size_t count, const std::string& names) const {
  if (positional_.size() < count) throw UsageError{"missing " + names + " (" + usage_ + ")"};
  if (positional_.size() > count) {
    throw UsageError{"unexpected argument '" + positional_[count] + "' (" + usage_ + ")"};
  }
}

std::optional<std::string> ParsedOptions::Text(const std::string& name) const {
  const auto it = values_.find(name);
  if (it == values_.end()) return std::nullopt;
  return it->second;
}

std::optional<double> ParsedOptions::Number(const std::string& name) const {
  const OptionSpec& o = Checked(*command_, name, OptionSpec::Kind::kNumber, OptionSpec::Kind::kNumber);
  const std::optional<std::string> text = Text(name);
  if (!text) return std::nullopt;
  const std::optional<double> value = ParseFiniteNumber(*text);
  if (!value) throw UsageError{name + ": not a finite number (got '" + *text + "'; " + usage_ + ")"};
  const bool low = o.min_open ? !(*value > o.min) : *value < o.min;
  if (low || *value > o.max) {
    throw UsageError{name + " must be " + (o.min_open ? "> " : ">= ") + FormatNumber(o.min) +
                     (std::isfinite(o.max) ? " and <= " + FormatNumber(o.max) : "") + " (got '" + *text + "')"};
  }
  return value;
}

std::optional<long> ParsedOptions::Integer(const std::string& name) const {
  const OptionSpec& o = Checked(*command_, name, OptionSpec::Kind::kInteger, OptionSpec::Kind::kInteger);
  const std::optional<std::string> text = Text(name);
  if (!text) return std::nullopt;
  const std::optional<double> value = ParseFiniteNumber(*text);
  if (!value || *value != std::floor(*value) || *value < o.min || *value > o.max) {
    throw UsageError{name + " must be an integer in " + RangeText(o) + " (got '" + *text + "')"};
  }
  return static_cast<long>(*value);
}

}  // namespace lpv::cli
