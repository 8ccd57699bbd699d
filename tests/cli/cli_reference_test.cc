// Tests of the command definitions (lpv/cli/command_spec.h) through the
// program: docs/cli.md holds exactly the reference the definitions generate,
// every command has `--help`, every option its help lists is one the parser
// accepts (and others are refused), and an option's range is the same in
// every command that takes it (issue 25 item 3).
#include <gtest/gtest.h>

#include <set>
#include <string>
#include <vector>

#include "tests/support/cli_runner.h"

namespace {

using lpv::testing_support::ReadTextFile;
using lpv::testing_support::RunLpv;

constexpr const char* kBegin = "<!-- BEGIN GENERATED: lpv help --markdown -->\n";
constexpr const char* kEnd = "<!-- END GENERATED -->";

std::string Reference() {
  const auto r = RunLpv("help --markdown");
  EXPECT_EQ(r.status, 0) << r.err;
  return r.out;
}

// Command name -> the options of its table, from the generated reference:
// headings "### `lpv NAME`" and rows "| `--option VALUE` | ...". (Plain
// string matching: std::regex trips GCC 12's -Wmaybe-uninitialized in the
// sanitizer build.)
std::vector<std::pair<std::string, std::vector<std::string>>> CommandsAndOptions(const std::string& reference) {
  std::vector<std::pair<std::string, std::vector<std::string>>> out;
  const std::string heading = "### `lpv ";
  const std::string row = "| `--";
  std::size_t start = 0;
  while (start < reference.size()) {
    std::size_t end = reference.find('\n', start);
    if (end == std::string::npos) end = reference.size();
    const std::string line = reference.substr(start, end - start);
    if (line.rfind(heading, 0) == 0 && line.size() > heading.size() && line.back() == '`') {
      out.push_back({line.substr(heading.size(), line.size() - heading.size() - 1), {}});
    } else if (line.rfind(row, 0) == 0 && !out.empty()) {
      const std::size_t name_end = line.find_first_of(" `", row.size());
      out.back().second.push_back(line.substr(row.size() - 2, name_end - (row.size() - 2)));
    }
    start = end + 1;
  }
  return out;
}

TEST(CliReferenceTest, DocsHoldTheGeneratedReference) {
  const std::string doc = ReadTextFile(std::string(LPV_SOURCE_DIR) + "/docs/cli.md");
  const std::size_t begin = doc.find(kBegin);
  const std::size_t end = doc.find(kEnd);
  ASSERT_NE(begin, std::string::npos) << "docs/cli.md has no generated reference";
  ASSERT_NE(end, std::string::npos);
  const std::string in_doc = doc.substr(begin + std::string(kBegin).size(), end - begin - std::string(kBegin).size());
  EXPECT_EQ(in_doc, Reference())
      << "docs/cli.md is stale: run python3 tests/cli/update_cli_reference.py " << LPV_CLI_PATH;
}

TEST(CliReferenceTest, EveryCommandHasHelpAndTheParserTakesWhatItLists) {
  const auto commands = CommandsAndOptions(Reference());
  ASSERT_GE(commands.size(), 12u);
  const auto global = RunLpv("--help");
  ASSERT_EQ(global.status, 0);
  for (const auto& [name, options] : commands) {
    SCOPED_TRACE(name);
    EXPECT_NE(global.out.find("  " + name + " "), std::string::npos) << "lpv --help omits " << name;
    const auto help = RunLpv(name + " --help");
    EXPECT_EQ(help.status, 0) << help.err;
    EXPECT_EQ(help.out.rfind("usage: lpv " + name + " ", 0), 0u) << help.out;
    EXPECT_EQ(RunLpv("help " + name).out, help.out);
    ASSERT_FALSE(options.empty());
    for (const std::string& option : options) {
      EXPECT_NE(help.out.find("  " + option), std::string::npos) << option;
      // Without its arguments the command stops with a usage error, but
      // never one that calls a listed option unknown.
      const auto r = RunLpv(name + " " + option);
      EXPECT_EQ(r.status, 2) << option << ": " << r.err;
      EXPECT_EQ(r.err.find("unknown option"), std::string::npos) << option << ": " << r.err;
    }
    const auto unknown = RunLpv(name + " x --frobnicate");
    EXPECT_EQ(unknown.status, 2);
    EXPECT_NE(unknown.err.find("unknown option '--frobnicate'"), std::string::npos) << unknown.err;
  }
}

TEST(CliReferenceTest, AnOptionHasOneRangeInEveryCommand) {
  // --tol was (0, 0.5] in search and (0, 1) in rates before the definitions
  // were shared; --decay was [0, inf) in certify and [0, 1e6] in synthesize.
  const std::string file = lpv::testing_support::ProblemPath("spring.json");
  for (const std::string& command : {"search " + file + " --over rate", "rates " + file}) {
    const auto r = RunLpv(command + " --tol 0.7");
    EXPECT_EQ(r.status, 2) << command;
    EXPECT_NE(r.err.find("--tol must be > 0 and <= 0.5 (got '0.7')"), std::string::npos) << command << ": " << r.err;
  }
  for (const std::string& command :
       {"certify " + file, "export-sdpa " + file + " out.dat-s", "synthesize " + file, "interpolate " + file + " --table t.json"}) {
    const auto r = RunLpv(command + " --decay 2e6");
    EXPECT_EQ(r.status, 2) << command;
    EXPECT_NE(r.err.find("--decay must be >= 0 and <= 1000000 (got '2e6')"), std::string::npos)
        << command << ": " << r.err;
  }
}

TEST(CliReferenceTest, ValuesMayBeNegativeNumbersAndFlagsTakeNone) {
  const std::string file = lpv::testing_support::ProblemPath("spring.json");
  // "-1" is a value, not an option: the range check refuses it.
  const auto negative = RunLpv("certify " + file + " --decay -1");
  EXPECT_EQ(negative.status, 2);
  EXPECT_NE(negative.err.find("--decay must be >= 0"), std::string::npos) << negative.err;
  const auto flag = RunLpv("certify " + file + " --json=yes");
  EXPECT_EQ(flag.status, 2);
  EXPECT_NE(flag.err.find("--json takes no value (got 'yes')"), std::string::npos) << flag.err;
  const auto twice = RunLpv("certify " + file + " --json --json");
  EXPECT_NE(twice.err.find("--json given more than once"), std::string::npos) << twice.err;
  const auto choice = RunLpv("certify " + file + " --solver mosek");
  EXPECT_NE(choice.err.find("--solver must be ipopt|csdp (got 'mosek')"), std::string::npos) << choice.err;
}

}  // namespace
