// Entry point of the `lpv` command-line program: dispatches to subcommands
// and maps exceptions to the exit statuses of FORMATS.md.
#include <cstring>
#include <exception>
#include <fstream>
#include <iostream>
#include <string>

#include "lpv/cli/commands.h"
#include "lpv/core/build_info.h"
#include "lpv/core/error.h"

namespace {

void PrintUsage(std::ostream& out) {
  out << "usage: lpv COMMAND [ARGS...]\n"
         "commands:\n"
         "  simulate lesson [--nodes 0,0.5,1 | --table T.json] [--integrator rk4|cvode] [--dt 0.002]\n"
         "                  [--duration 40] [--csv FILE] [--json] [--rtol 1e-8] [--atol 1e-10]\n"
         "      the lesson's scheduled second-order axis (sampled-data loop)\n"
         "  validate FILE [--json]\n"
         "      load an lpv-problem/1 file (or a gain table, campaign, nonlinear plant) with\n"
         "      every check of its format\n"
         "  export-sdpa FILE OUT [--decay 0] [--condition-bound 1e4] [--json]\n"
         "      write the quadratic-stability LMI of the file's A (constant P at the\n"
         "      vertices, box corners or grid points) to OUT in SDPA sparse format\n"
         "  certify FILE [--lyapunov constant|affine|poly:G|basis:F1,F2,...] [--decay A] [--condition-bound K]\n"
         "               [--solver ipopt|csdp] [--max-cells N] [--polya D] [--whole-set refinement|polya]\n"
         "               [--rate-term auto|vertices|slack] [--max-scalars M] [--no-nested]\n"
         "               [--table TABLE.json] [--evidence DIR] [--quiet] [--json]\n"
         "      stability of dx/dt = A(rho) x over the whole parameter set at the file's\n"
         "      rate bounds, with a verified Lyapunov certificate of the class given\n"
         "      (poorer classes nested unless --no-nested); with --table, of A - Bu K\n"
         "  search FILE --over rate|rate:NAME|range:NAME|decay [--tol 1e-3] [--max-evaluations 40]\n"
         "              [--no-warm-start] [--table TABLE.json] [certify options] [--quiet] [--json]\n"
         "      the largest rate bound, range scaling or decay rate that certify proves,\n"
         "      as a bracket [certified, not certified]\n"
         "  gain FILE [--lyapunov constant|affine|poly:G|basis:F1,F2,...] [--polya D] [--solver ipopt|csdp]\n"
         "            [--max-cells N] [--table TABLE.json] [--refinement-steps N] [--quiet] [--json]\n"
         "      a certified upper bound on the induced L2 gain w -> z over the set; with\n"
         "      --table, of the closed loop (A - Bu K, B, C - Du K, D)\n"
         "  certify lesson [--nodes 0,0.5,1 | --table T.json] [--rate 0.9] [--no-search] [certify options]\n"
         "      the lesson's gain table: the interpolated closed loop over the envelope\n"
         "  verify DIR [--json]\n"
         "      re-verify an evidence package (checksums, certificate P or Z) without\n"
         "      solving: exit 0 checks out, 3 does not, 2 unreadable\n"
         "  falsify FILE|lesson [--table T.json] [--rate NU] [--horizon T] [--waypoints K] [--starts N]\n"
         "               [--seed S] [--csv FILE] [--quiet] [--json]\n"
         "      search admissible schedules for one along which dx/dt = A(rho(t)) x grows\n"
         "      (optimised periodic schedules, Floquet growth rate confirmed with CVODE)\n"
         "  rates FILE|lesson [--table T.json] [--classes 'C1;C2'] [--nodes ...] [--tol T]\n"
         "                    [--solver ipopt|csdp] [--csv FILE] [--quiet] [--json]\n"
         "      per Lyapunov class the largest certified rate bound, and the smallest rate\n"
         "      bound at which a destabilising schedule is found\n"
         "  campaign FILE [--threads N] [--shard i/N] [--out RESULTS.json] [--csv FILE] [--quiet] [--json]\n"
         "  campaign merge RESULTS.json... [--out FILE] [--csv FILE] [--json]\n"
         "      a verification campaign of the lesson's loop (transitions, Monte Carlo,\n"
         "      faults) with pass/fail criteria; shards and their merge\n"
         "  synthesize FILE|lesson [--lyapunov C] [--decay A] [--effort MU] [--damping Z]\n"
         "                         [--max-frequency W] [--l2] [--polya D] [--table-out T.json]\n"
         "                         [--evidence DIR] [--solver ipopt|csdp] [--json]\n"
         "      state feedback u = -K(rho) x by LMIs, tabulated at nodes, and the tabulated\n"
         "      loop certified as the runtime interpolates it; lesson [--nodes ...] [--rate NU]:\n"
         "      the lesson's plant end to end, simulated beside the lesson's table (CVODE)\n"
         "  interpolate FILE --table T.json [--lyapunov C] [--decay A] [--subdivisions S]\n"
         "                   [--samples Q] [--no-falsify] [--table-out OUT.json] [--solver ipopt|csdp]\n"
         "                   [--quiet] [--json]\n"
         "      stability-preserving interpolation of a gain table (nodal Y, K = W Y^-1),\n"
         "      compared with plain linear interpolation of K: certificates, frozen\n"
         "      stability, falsification; writes OUT only when certified (else exit 3)\n"
         "  --version, --help\n"
         "exit status: 0 ran (whatever the verdict), 2 bad usage or input, 3 a package that does not\n"
         "check out (verify) or a certified output that could not be written (interpolate), 1 internal\n"
         "failure; progress goes to stderr (--quiet silences it), reports to stdout\n";
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    PrintUsage(std::cerr);
    return 2;
  }
  const std::string command = argv[1];
  lpv::cli::Args args(argv + 2, argv + argc);
  try {
    if (command == "--help" || command == "-h" || command == "help") {
      PrintUsage(std::cout);
      return 0;
    }
    if (command == "--version") {
      std::cout << "lpv " << LPV_VERSION_STRING << " (instruction set " << lpv::InstructionSet()
                << ")\n";
      return 0;
    }
    if (command == "simulate") return lpv::cli::RunSimulate(args);
    if (command == "validate") return lpv::cli::RunValidate(args);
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
    if (!names_an_argument && !args.empty() && !args[0].empty() && args[0][0] != '-' && args[0] != "lesson" &&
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
