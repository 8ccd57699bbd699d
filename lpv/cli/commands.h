// Subcommands of the `lpv` program. Each takes the arguments after its name
// and returns the process exit status (docs/cli.md): 0 when the command ran
// (whatever the verdict), 2 for bad input or usage, 1 for internal failures,
// 3 when a certified output that was asked for (a table under a name that
// claims a certificate) could not be written because the result is not
// certified. Each command lives in its own <name>_command.cc.
#ifndef LPV_CLI_COMMANDS_H_
#define LPV_CLI_COMMANDS_H_

#include <string>
#include <vector>

namespace lpv::cli {

/// Exit status when a requested certified output is not written (see above).
constexpr int kExitNotCertified = 3;

/// Thrown by a command for a usage error (exit status 2).
struct UsageError {
  std::string message;
};

using Args = std::vector<std::string>;

/// `lpv simulate lesson [--nodes ...] [--integrator rk4|cvode] [--dt DT]
///  [--duration T] [--csv FILE] [--json]`
int RunSimulate(const Args& args);
/// `lpv validate FILE [--json]`: loads an lpv-problem/1 file with every check
/// of docs/formats.md and prints a summary of what it holds.
int RunValidate(const Args& args);
/// `lpv trim PLANT.json [--json]`: trims an lpv-plant/1 file at every node
/// of its parameters' grid (lpv::TrimPlant, Ipopt) and prints each node's
/// trim, residual and status (trim_command.cc).
int RunTrim(const Args& args);
/// `lpv export-sdpa FILE OUT [--decay A] [--condition-bound K] [--json]`:
/// writes the quadratic-stability LMI of the file's A (constant P at the
/// points of lpv::ConstantLyapunovPoints; lpv::BuildQuadraticStabilityLmi
/// with decay rate A >= 0 in 1/s, default 0, and condition bound K > 1,
/// default 1e4) to OUT in SDPA sparse format and prints one summary line.
int RunExportSdpa(const Args& args);
/// `lpv certify FILE [--lyapunov constant|affine|poly:G] [--decay A]
///  [--condition-bound K] [--solver ipopt|csdp] [--max-cells N] [--json]`:
/// stability over the whole parameter set at the file's rate bounds
/// (lpv::CertifyModel).
int RunCertify(const Args& args);
/// `lpv search FILE --over rate|rate:NAME|range:NAME|decay [--tol T] ...`:
/// the largest certified value as a bracket (lpv::SearchModel).
int RunSearch(const Args& args);
/// `lpv gain FILE [--lyapunov ...] [--solver ...] [--json]`: a certified
/// bound on the induced L2 gain w -> z (lpv::L2GainModel).
int RunGain(const Args& args);
/// `lpv verify DIR [--json]`: re-verifies an evidence package without
/// solving (lpv::ReadEvidence, lpv::RecheckEvidence).
int RunVerify(const Args& args);

/// `lpv falsify FILE ...` (falsify_command.cc).
int RunFalsify(const Args& args);

/// `lpv rates FILE|lesson ...` (rates_command.cc).
int RunRates(const Args& args);

/// `lpv campaign FILE ...` and `lpv campaign merge ...` (campaign_command.cc).
int RunCampaignCommand(const Args& args);

/// `lpv synthesize FILE ...` (synthesize_command.cc).
int RunSynthesize(const Args& args);

/// `lpv interpolate FILE --table T ...` (interpolate_command.cc).
int RunInterpolate(const Args& args);

}  // namespace lpv::cli

#endif  // LPV_CLI_COMMANDS_H_
