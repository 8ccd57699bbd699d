// Evidence packages (§8.3: "preserve the model version, ... grid,
// controller-design settings, table checksum, ... and software version"):
// a directory holding evidence.json and copies of the inputs it refers to,
// each with its SHA-256, so that the certificate can be re-verified later
// without re-solving any LMI (`lpv verify DIR`).
//
// evidence.json ("format": "lpv-evidence/1") holds: the command, the versions
// of lpv, Eigen and both LMI backends linked into it ("ipopt", "csdp"; the
// settings' "solver" names the one that ran), the creation time (UTC), the
// files with their checksums, the subject ("file": a copied lpv-problem/1 file
// "model.json"; "file+table": with the gain table "table.json"; a registered
// plant's name, e.g. "lesson": its table "table.json" with the nodes and rate
// bound, rebuilt by `lpv verify` through lpv/plant/registered_plant.h),
// the parameter set certified over (ranges, rates, grids), the settings
// (Lyapunov class, decay rate, condition bound, solver and its tolerance), the
// verdict, margin and guarantee, the certificate (basis, P_k) and the
// refinement's axes.
#ifndef LPV_ANALYSIS_EVIDENCE_H_
#define LPV_ANALYSIS_EVIDENCE_H_

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "lpv/analysis/certify.h"
#include "lpv/analysis/matrix_function.h"
#include "lpv/analysis/problem_scaling.h"
#include "lpv/core/error.h"
#include "lpv/model/parameter.h"
#include "lpv/model/parameter_matrix.h"

namespace lpv {

/// A file copied into the package.
struct EvidenceFile {
  std::string name;   ///< file name inside the package ("model.json", "table.json")
  std::string bytes;  ///< its exact content
};

/// What the caller knows about the certification it packages.
struct EvidenceRequest {
  std::string command;               ///< the command line, for the record
  std::string subject;               ///< "file", "file+table" or a registered plant's name
  std::vector<EvidenceFile> files;   ///< copied and checksummed
  nlohmann::ordered_json settings;   ///< solver name, tolerance, ... (free-form)
  nlohmann::ordered_json subject_data;  ///< e.g. the lesson's nodes and rate
};

/// Writes `dir`/evidence.json and the files (creating `dir`, which must not
/// exist or be an empty directory). `parameters`: the set certified over
/// (empty for a polytope, whose weights are the parameters); `axes`: the
/// refinement's initial axes (Certify's sample axes); `polytope_vertices`:
/// N for a polytope (0 otherwise). Throws InputError when the directory
/// cannot be created or written, or is not empty.
void WriteEvidence(const std::string& dir, const EvidenceRequest& request, const CertifyReport& report,
                   const CertifyOptions& options, const ParameterSet& parameters,
                   const std::vector<std::vector<double>>& axes, std::size_t polytope_vertices);

/// A copied file whose content no longer has the recorded SHA-256: the
/// package does not check out (`lpv verify` reports it as not verified,
/// exit 3, unlike a package that cannot be read at all).
class ChecksumMismatch : public InputError {
 public:
  using InputError::InputError;
};

/// A package read back, checksums checked.
struct EvidencePackage {
  nlohmann::json document;  ///< evidence.json
  std::string subject;
  /// File name -> content, for the files listed (all checksums matched).
  std::vector<EvidenceFile> files;
  ParameterSet parameters;       ///< as recorded
  std::size_t polytope_vertices = 0;
  std::vector<std::vector<double>> axes;
  LyapunovBasis basis;
  std::vector<Eigen::MatrixXd> P;
  double decay = 0.0;
  std::string guarantee;  ///< as recorded
  std::string verdict;    ///< as recorded
  double margin = 0.0;    ///< as recorded
  /// The scale-free form the certificate was found and is checked in (as
  /// recorded; identity for packages without one).
  ProblemScaling scaling;
  /// Infeasible verdicts: the certificate (one matrix per LMI of the
  /// feasibility form at `samples`, in the scale-free form), the sample
  /// points it was found at and the radius it was recorded to exclude.
  std::vector<Eigen::MatrixXd> Z;
  std::vector<Eigen::VectorXd> samples;
  double infeasibility_radius = 0.0;
  /// The polytope certificate's rate slack, when it has one.
  bool has_rate_slack = false;
  SimplexRateSlack rate_slack;
  /// The content of a listed file (InputError when not listed).
  const std::string& File(const std::string& name) const;
};

/// Reads `dir`/evidence.json and every file it lists. Throws InputError for
/// a missing or malformed document or a missing file, ChecksumMismatch (an
/// InputError) for a checksum that does not match (the message names the
/// file and both digests).
EvidencePackage ReadEvidence(const std::string& dir);

/// The system a package is re-checked against, rebuilt by the caller from
/// the package's copied files and the model's own data, never from the
/// editable document.
struct EvidenceSystem {
  MatrixFunctionPtr A;
  bool polytope = false;       ///< A is a function of the simplex weights
  std::size_t vertices = 0;    ///< polytope: the vertex count
  /// Polytope: the model's bound nu on |alpha_i'| (+inf when unbounded).
  double simplex_rate = 0.0;
  /// Box: the parameter set certified over (the model's, or for the lesson
  /// the one its rate and nodes define).
  ParameterSet parameters;
  /// Box: A is multi-affine (or constant), so a constant P may be checked at
  /// the corners alone.
  bool vertex_convexity = false;
  /// Box: A's polynomial terms when A is polynomial or constant (the data of
  /// the box Polya conditions, box_polya.h); empty otherwise.
  std::vector<PolynomialTerm> polynomial;
};

/// The independent re-check of a recorded certificate (no LMI is solved):
///  - the recorded parameters must equal system.parameters;
///  - the guarantee must be one the system admits (vertex convexity: a
///    constant P on a polytope or on a multi-affine box model; Polya
///    coefficients: polytopes; cell refinement: boxes);
///  - the P_k must be n x n, finite and symmetric, one per basis term;
///  - rate vertices are recomputed from the system (parameters' rates, or
///    the model's simplex_rate);
///  - the check runs with the recorded max_cells and margin_fraction, and
///    its margin must equal the recorded one (to 1e-9 relative).
/// An infeasible verdict is re-checked too: the feasibility form of the
/// recorded class (BuildLyapunovLmi kFeasibility) is rebuilt from the system
/// at the recorded samples, which must lie in the parameter set, with rate
/// vertices recomputed from the system, and the recorded Z must pass
/// CheckInfeasibilityCertificate with StabilityVerdictOptions(); `margin` is
/// then the certified radius (every condition ratio below it is excluded)
/// and must equal the recorded infeasibility_radius (1e-9 relative).
/// Any other recorded verdict (unknown) does not pass: there is nothing to
/// re-check.
struct EvidenceCheck {
  bool passed = false;
  double margin = 0.0;  ///< recomputed (cell bound, vertex or coefficient minimum)
  long cells = 0;
  std::string summary;
};

EvidenceCheck RecheckEvidence(const EvidencePackage& package, const EvidenceSystem& system);

}  // namespace lpv

#endif  // LPV_ANALYSIS_EVIDENCE_H_
