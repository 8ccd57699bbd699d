// Entry point of the `lpv` command-line program: dispatches to subcommands
// and maps exceptions to the exit statuses of docs/formats.md; `lpv --help`
// and `lpv COMMAND --help` come from the definitions of command_spec.h.
#include <cstring>
#include <exception>
#include <fstream>
#include <iostream>
#include <string>

#include "lpv/cli/command_spec.h"
#include "lpv/cli/commands.h"
#include "lpv/core/build_info.h"
#include "lpv/core/error.h"
#include "lpv/plant/registered_plant.h"
#include "examples/lesson/lesson_registration.h"

namespace {

void PrintUsage(std::ostream& out) { out << lpv::cli::GlobalHelpText(); }

// `lpv COMMAND --help` (or -h) anywhere among the command's arguments.
bool AsksForHelp(const lpv::cli::Args& args) {
  for (const std::string& a : args) {
    if (a == "--help" || a == "-h") return true;
  }
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  // The lesson's loop is a plant like any other: registered, not built in.
  lpv::lesson::RegisterLesson();
  if (argc < 2) {
    PrintUsage(std::cerr);
    return 2;
  }
  const std::string command = argv[1];
  lpv::cli::Args args(argv + 2, argv + argc);
  try {
    if (command == "--help" || command == "-h" || (command == "help" && args.empty())) {
      PrintUsage(std::cout);
      return 0;
    }
    if (command == "--version") {
      std::cout << "lpv " << LPV_VERSION_STRING << " (instruction set " << lpv::InstructionSet()
                << ")\n";
      return 0;
    }
    if (const lpv::cli::CommandSpec* spec = lpv::cli::FindCommand(command); spec != nullptr && AsksForHelp(args)) {
      std::cout << lpv::cli::HelpText(*spec);
      return 0;
    }
    if (command == "help" && args.size() == 1 && args[0] == "--markdown") {
      std::cout << lpv::cli::MarkdownReference();  // docs/cli.md's reference part
      return 0;
    }
    if (command == "help" && args.size() == 1 && lpv::cli::FindCommand(args[0]) != nullptr) {
      std::cout << lpv::cli::HelpText(*lpv::cli::FindCommand(args[0]));
      return 0;
    }
    if (command == "simulate") return lpv::cli::RunSimulate(args);
    if (command == "validate") return lpv::cli::RunValidate(args);
    if (command == "trim") return lpv::cli::RunTrim(args);
    if (command == "export-sdpa") return lpv::cli::RunExportSdpa(args);
    if (command == "certify") return lpv::cli::RunCertify(args);
    if (command == "search") return lpv::cli::RunSearch(args);
    if (command == "gain") return lpv::cli::RunGain(args);
    if (command == "verify") return lpv::cli::RunVerify(args);
    if (command == "falsify") return lpv::cli::RunFalsify(args);
    if (command == "rates") return lpv::cli::RunRates(args);
    if (command == "campaign") return lpv::cli::RunCampaignCommand(args);
    if (command == "synthesize") return lpv::cli::RunSynthesize(args);
    if (command == "interpolate") return lpv::cli::RunInterpolate(args);
    std::cerr << "lpv: unknown command '" << command << "'\n";
    PrintUsage(std::cerr);
    return 2;
  } catch (const lpv::cli::UsageError& e) {
    std::cerr << "lpv " << command << ": " << e.message << "\n";
    return 2;
  } catch (const lpv::InputError& e) {
    // An error found in the analysis (a size limit, a solver option) names
    // its stage, not the file: the file given first is named too, so that a
    // script running many files knows which one (issue 24 item 10).
    std::string what = e.what();
    bool names_an_argument = false;  // a file given anywhere (--table T.json) counts
    for (const std::string& a : args) {
      names_an_argument = names_an_argument || (a.size() >= 3 && a[0] != '-' && what.find(a) != std::string::npos);
    }
    if (!names_an_argument && !args.empty() && !args[0].empty() && args[0][0] != '-' && !lpv::FindPlant(args[0]) &&
        args[0] != "merge" && std::ifstream(args[0]).good()) {
      what = args[0] + ": " + what;
    }
    std::cerr << "lpv " << command << ": error: " << what << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "lpv " << command << ": internal error: " << e.what() << "\n";
    return 1;
  }
}
