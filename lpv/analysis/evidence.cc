#include "lpv/analysis/evidence.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "lpv/analysis/box_polya.h"
#include "lpv/analysis/certify_json.h"
#include "lpv/analysis/lyapunov_lmi.h"
#include "lpv/analysis/problem_scaling.h"
#include "lpv/analysis/symmetric_eigen.h"
#include "lpv/analysis/sample_points.h"
#include "lpv/analysis/simplex_lyapunov.h"
#include "lpv/core/internal/file_format.h"
#include "lpv/core/internal/json_text.h"
#include "lpv/core/internal/json_values.h"
#include "lpv/core/build_info.h"
#include "lpv/core/error.h"
#include "lpv/core/input_file.h"
#include "lpv/core/sha256.h"
#include "lpv/lmi/verdict.h"

#ifndef LPV_VERSION_STRING
#define LPV_VERSION_STRING "unknown"
#endif
#ifndef LPV_IPOPT_VERSION
#define LPV_IPOPT_VERSION "unknown"
#endif
#ifndef LPV_CSDP_VERSION
#define LPV_CSDP_VERSION "unknown"
#endif

namespace lpv {

namespace {

using Json = nlohmann::ordered_json;
constexpr const char* kFormat = "lpv-evidence/1";
constexpr const char* kDocument = "evidence.json";

std::string UtcNow() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buffer[32];
  std::strftime(buffer, sizeof(buffer), "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buffer;
}

Json RateJson(const RateBound& r) {
  switch (r.kind()) {
    case RateBoundKind::kUnbounded:
      return "unbounded";
    case RateBoundKind::kZero:
      return 0;
    default:
      return Json::array({r.lower(), r.upper()});
  }
}

RateBound RateFrom(const nlohmann::json& j, const std::string& source) {
  if (j.is_string() && j.get<std::string>() == "unbounded") return RateBound::Unbounded();
  if (j.is_number() && j.get<double>() == 0.0) return RateBound::Zero();
  if (j.is_array() && j.size() == 2 && j[0].is_number() && j[1].is_number()) {
    return RateBound::Interval(j[0].get<double>(), j[1].get<double>());
  }
  ThrowInputError(source, "parameters[].rate", "expected \"unbounded\", 0 or [lo, hi]", internal::QuoteJson(j));
}

Eigen::MatrixXd MatrixFrom(const nlohmann::json& j, const std::string& source, const std::string& field) {
  if (!j.is_array() || j.empty() || !j[0].is_array()) ThrowInputError(source, field, "expected a list of rows");
  Eigen::MatrixXd m(static_cast<Eigen::Index>(j.size()), static_cast<Eigen::Index>(j[0].size()));
  for (std::size_t r = 0; r < j.size(); ++r) {
    if (!j[r].is_array() || j[r].size() != j[0].size()) ThrowInputError(source, field, "rows of different lengths");
    for (std::size_t c = 0; c < j[r].size(); ++c) {
      if (!j[r][c].is_number()) ThrowInputError(source, field, "non-numeric entry");
      m(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = j[r][c].get<double>();
    }
  }
  return m;
}

Eigen::VectorXd VectorFrom(const nlohmann::json& j, const std::string& source, const std::string& field) {
  if (!j.is_array()) ThrowInputError(source, field, "expected a list of numbers");
  Eigen::VectorXd v(static_cast<Eigen::Index>(j.size()));
  for (std::size_t i = 0; i < j.size(); ++i) {
    if (!j[i].is_number()) ThrowInputError(source, field, "non-numeric entry");
    v(static_cast<Eigen::Index>(i)) = j[i].get<double>();
  }
  return v;
}

// The Lyapunov basis of a recorded certificate (P's or Z's): "basis",
// "offset", "scale", optional "functions", "mix" and "shift".
void ReadBasis(const nlohmann::json& c, const ParameterSet& parameters, const std::string& path,
               const std::string& field, LyapunovBasis* basis) {
  basis->exponents = c.at("basis").get<std::vector<std::vector<int>>>();
  basis->offset = VectorFrom(c.at("offset"), path, field + ".offset");
  basis->scale = VectorFrom(c.at("scale"), path, field + ".scale");
  const std::size_t d = static_cast<std::size_t>(basis->offset.size());
  basis->depends.assign(d, false);
  for (const auto& e : basis->exponents) {
    if (e.size() != d) ThrowInputError(path, field + ".basis", "exponent vector of the wrong length");
    for (std::size_t j = 0; j < d; ++j) basis->depends[j] = basis->depends[j] || e[j] > 0;
  }
  if (c.contains("functions")) {
    for (const auto& f : c.at("functions")) {
      basis->functions.push_back(MakeBasisFunction(f.get<std::string>(), parameters, path));
      for (std::size_t j = 0; j < d && j < parameters.size(); ++j) {
        basis->depends[j] = basis->depends[j] || basis->functions.back().value.DependsOn(j);
      }
    }
  }
  if (c.contains("mix")) {
    basis->mix = MatrixFrom(c.at("mix"), path, field + ".mix");
    basis->shift = VectorFrom(c.at("shift"), path, field + ".shift");
  }
}

void WriteBytes(const std::filesystem::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out << bytes;
  out.close();
  if (!out) ThrowInputError(path.string(), "", "cannot write the file");
}

}  // namespace

const std::string& EvidencePackage::File(const std::string& name) const {
  for (const EvidenceFile& f : files) {
    if (f.name == name) return f.bytes;
  }
  ThrowInputError("evidence package", "files", "no file named '" + name + "' is listed");
}

void WriteEvidence(const std::string& dir, const EvidenceRequest& request, const CertifyReport& report,
                   const CertifyOptions& options, const ParameterSet& parameters,
                   const std::vector<std::vector<double>>& axes, std::size_t polytope_vertices) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path root(dir);
  if (fs::exists(root, ec)) {
    if (!fs::is_directory(root, ec) || !fs::is_empty(root, ec)) {
      ThrowInputError(dir, "--evidence", "exists and is not an empty directory (an evidence package is never overwritten)");
    }
  } else if (!fs::create_directories(root, ec) || ec) {
    ThrowInputError(dir, "--evidence", "cannot create the directory: " + ec.message());
  }
  Json doc;
  doc["format"] = kFormat;
  doc["created_utc"] = UtcNow();
  doc["command"] = request.command;
  const std::string eigen = std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) + "." +
                            std::to_string(EIGEN_MINOR_VERSION);
  doc["versions"] = {{"lpv", LPV_VERSION_STRING}, {"ipopt", LPV_IPOPT_VERSION}, {"csdp", LPV_CSDP_VERSION},
                     {"eigen", eigen}, {"instruction_set", InstructionSet()}};
  Json files = Json::array();
  for (const EvidenceFile& f : request.files) {
    WriteBytes(root / f.name, f.bytes);
    files.push_back({{"name", f.name}, {"sha256", Sha256Hex(f.bytes)}, {"bytes", f.bytes.size()}});
  }
  doc["files"] = files;
  doc["subject"] = request.subject;
  doc["subject_data"] = request.subject_data;
  Json params = Json::array();
  for (const Parameter& p : parameters.parameters()) {
    params.push_back({{"name", p.name()}, {"unit", p.unit()}, {"min", p.min()}, {"max", p.max()},
                      {"nominal", p.nominal()}, {"rate", RateJson(p.rate())},
                      {"grid", p.has_grid() ? p.grid() : std::vector<double>{}}});
  }
  doc["parameters"] = params;
  doc["polytope_vertices"] = polytope_vertices;
  Json settings = request.settings;
  settings["lyapunov"] = options.lyapunov.ToString();
  settings["decay"] = options.decay_rate;
  settings["condition_bound"] = options.condition_bound;
  settings["tolerance"] = options.solve.tolerance;
  settings["max_iterations"] = options.solve.max_iterations;
  settings["max_cells"] = options.whole_set.max_cells;
  settings["margin_fraction"] = options.whole_set.margin_fraction;
  settings["polya_order"] = options.polya_order;
  // A polytope's weight-rate vertices, as certified (empty otherwise).
  Json rates = Json::array();
  if (polytope_vertices > 0) {
    for (const Eigen::VectorXd& v : report.rate_vertices) rates.push_back(VectorJson(v));
  }
  settings["simplex_rate_vertices"] = rates;
  doc["settings"] = settings;
  doc["axes"] = axes;
  Json samples = Json::array();
  for (const Eigen::VectorXd& s : report.samples) samples.push_back(VectorJson(s));
  doc["samples"] = samples;
  doc["result"] = CertifyReportJson(report, options.decay_rate);
  WriteBytes(root / kDocument, doc.dump(2) + "\n");
}

EvidencePackage ReadEvidence(const std::string& dir) {
  namespace fs = std::filesystem;
  const std::string path = (fs::path(dir) / kDocument).string();
  EvidencePackage package;
  try {
    package.document = internal::ParseJsonText(ReadInputFile(path, "evidence document"), path);
  } catch (const nlohmann::json::exception& e) {
    ThrowInputError(path, "", std::string("invalid JSON: ") + e.what());
  }
  const nlohmann::json& doc = package.document;
  internal::CheckFileFormat(doc, path, kFormat);
  try {
    // The keys lpv verify reads, by type, naming the field (the rest of the
    // certificate falls to the catch below).
    const nlohmann::json& files = internal::RequireList(internal::RequireKey(doc, "files", path, ""), path, "files");
    for (std::size_t k = 0; k < files.size(); ++k) {
      const std::string at = "files[" + std::to_string(k) + "]";
      const nlohmann::json& f = internal::RequireObject(files[k], path, at);
      const std::string name = internal::ReadString(internal::RequireKey(f, "name", path, at), path, at + ".name");
      if (name.find('/') != std::string::npos || name.find("..") != std::string::npos) {
        ThrowInputError(path, at + ".name", "must be a plain file name", name);
      }
      EvidenceFile file{name, ReadInputFile((fs::path(dir) / name).string(), "evidence file")};
      const std::string digest = Sha256Hex(file.bytes);
      const std::string recorded =
          internal::ReadString(internal::RequireKey(f, "sha256", path, at), path, at + ".sha256");
      if (digest != recorded) {
        throw ChecksumMismatch(InputErrorMessage(path, "files[" + name + "].sha256",
                                                 "checksum mismatch: the file has " + digest +
                                                     ", the package records " + recorded));
      }
      package.files.push_back(std::move(file));
    }
    package.subject = internal::ReadString(internal::RequireKey(doc, "subject", path, ""), path, "subject");
    std::vector<Parameter> list;
    const nlohmann::json& parameters =
        internal::RequireList(internal::RequireKey(doc, "parameters", path, ""), path, "parameters");
    for (std::size_t k = 0; k < parameters.size(); ++k) {
      const std::string at = "parameters[" + std::to_string(k) + "]";
      const nlohmann::json& p = internal::RequireObject(parameters[k], path, at);
      const auto key = [&](const char* name) -> const nlohmann::json& { return internal::RequireKey(p, name, path, at); };
      const auto number = [&](const char* name) { return internal::ReadNumber(key(name), path, at + "." + name); };
      const nlohmann::json& grid_json = internal::RequireList(key("grid"), path, at + ".grid");
      std::vector<double> grid;
      for (std::size_t i = 0; i < grid_json.size(); ++i) {
        grid.push_back(internal::ReadNumber(grid_json[i], path, at + ".grid[" + std::to_string(i) + "]"));
      }
      list.emplace_back(internal::ReadString(key("name"), path, at + ".name"),
                        internal::ReadString(key("unit"), path, at + ".unit"), number("min"), number("max"),
                        number("nominal"), RateFrom(key("rate"), path), grid, path, "parameters");
    }
    package.parameters = ParameterSet(std::move(list), path);
    package.polytope_vertices = static_cast<std::size_t>(
        internal::ReadInteger(internal::RequireKey(doc, "polytope_vertices", path, ""), path, "polytope_vertices", 0,
                              std::numeric_limits<int>::max()));
    // The settings RecheckEvidence reads, by type (their values are the
    // re-check's to judge: a max_cells of 0 does not check out).
    const nlohmann::json& settings =
        internal::RequireObject(internal::RequireKey(doc, "settings", path, ""), path, "settings");
    if (settings.contains("max_cells")) {
      internal::ReadInteger(settings.at("max_cells"), path, "settings.max_cells", 0,
                            std::int64_t{1} << 53);
    }
    if (settings.contains("margin_fraction")) {
      internal::ReadNumber(settings.at("margin_fraction"), path, "settings.margin_fraction");
    }
    if (settings.contains("polya_order")) {
      internal::ReadInteger(settings.at("polya_order"), path, "settings.polya_order", 0,
                            std::numeric_limits<int>::max());
    }
    package.axes = doc.at("axes").get<std::vector<std::vector<double>>>();
    const nlohmann::json& result =
        internal::RequireObject(internal::RequireKey(doc, "result", path, ""), path, "result");
    package.verdict = internal::ReadString(internal::RequireKey(result, "verdict", path, "result"), path, "result.verdict");
    package.guarantee =
        internal::ReadString(internal::RequireKey(result, "guarantee", path, "result"), path, "result.guarantee");
    package.margin = internal::ReadNumber(internal::RequireKey(result, "margin", path, "result"), path, "result.margin");
    package.decay = internal::ReadNumber(internal::RequireKey(result, "decay", path, "result"), path, "result.decay");
    if (result.contains("scaling")) {
      const nlohmann::json& sc = result.at("scaling");
      package.scaling.time_scale = sc.at("time_scale").get<double>();
      package.scaling.state_scale = VectorFrom(sc.at("state_scale"), path, "result.scaling.state_scale");
      package.scaling.reference_rate = sc.value("reference_rate", 0.0);
    }
    if (package.verdict == "feasible") {
      const nlohmann::json& c = result.at("certificate");
      ReadBasis(c, package.parameters, path, "certificate", &package.basis);
      for (const auto& m : c.at("P")) package.P.push_back(MatrixFrom(m, path, "certificate.P"));
      if (package.P.size() != package.basis.size()) {
        ThrowInputError(path, "certificate.P", "one matrix per basis term is required");
      }
      if (c.contains("rate_slack")) {
        const nlohmann::json& rs = c.at("rate_slack");
        package.has_rate_slack = true;
        package.rate_slack.nu = rs.at("nu").get<double>();
        for (const auto& m : rs.at("Q")) package.rate_slack.Q.push_back(MatrixFrom(m, path, "certificate.rate_slack.Q"));
        for (const auto& m : rs.at("Z")) package.rate_slack.Z.push_back(MatrixFrom(m, path, "certificate.rate_slack.Z"));
        for (const auto& row : rs.at("X")) {
          package.rate_slack.X.emplace_back();
          for (const auto& m : row) package.rate_slack.X.back().push_back(MatrixFrom(m, path, "certificate.rate_slack.X"));
        }
      }
    } else if (package.verdict == "infeasible" && result.contains("infeasibility_certificate")) {
      const nlohmann::json& c = result.at("infeasibility_certificate");
      ReadBasis(c, package.parameters, path, "infeasibility_certificate", &package.basis);
      for (const auto& m : c.at("Z")) package.Z.push_back(MatrixFrom(m, path, "infeasibility_certificate.Z"));
      const nlohmann::json& radius = result.at("infeasibility_radius");
      package.infeasibility_radius = radius.is_number() ? radius.get<double>() : 0.0;
      for (const auto& s : doc.at("samples")) package.samples.push_back(VectorFrom(s, path, "samples"));
    }
  } catch (const nlohmann::json::exception& e) {
    ThrowInputError(path, "", std::string("malformed evidence document: ") + e.what());
  }
  return package;
}

namespace {

// The re-check of an infeasibility certificate: the feasibility form of the
// recorded class (BuildLyapunovLmi kFeasibility: P(rho_s) >= I and
// -(A'P + PA + dP/dt + 2 alpha P) >= I at every sample and rate vertex) is
// rebuilt from the system in the recorded scale-free form, at the recorded
// samples, which must lie in the parameter set (a certificate at points
// outside it would say nothing about the set), with the rate vertices
// recomputed from the system; the recorded Z must pass
// CheckInfeasibilityCertificate at the resolution of stability verdicts.
EvidenceCheck RecheckInfeasible(const EvidencePackage& package, const EvidenceSystem& system,
                                const MatrixFunction& A, double sigma, double decay) {
  EvidenceCheck check;
  auto fail = [&](const std::string& why) {
    check.passed = false;
    check.summary = "NOT verified: " + why;
    return check;
  };
  const std::size_t d = A.dims();
  if (package.samples.empty()) return fail("the infeasibility certificate lists no sample points");
  for (const Eigen::VectorXd& s : package.samples) {
    if (static_cast<std::size_t>(s.size()) != d || !s.allFinite()) {
      return fail("a recorded sample point does not have " + std::to_string(d) + " finite coordinates");
    }
    if (system.polytope) {
      if ((s.array() < 0.0).any() || std::abs(s.sum() - 1.0) > 8.0 * std::numeric_limits<double>::epsilon() * d) {
        return fail("a recorded sample point is not in the simplex of the weights");
      }
    } else {
      for (std::size_t j = 0; j < d; ++j) {
        const double v = s(static_cast<Eigen::Index>(j));
        if (v < system.parameters[j].min() || v > system.parameters[j].max()) {
          return fail("a recorded sample point is outside the range of '" + system.parameters[j].name() + "'");
        }
      }
    }
  }
  std::vector<Eigen::VectorXd> rates;
  if (system.polytope) {
    for (const auto& e : package.basis.exponents) {
      for (int k : e) {
        if (k != 0) return fail("an infeasibility certificate on a polytope is re-checked for a constant P only");
      }
    }
    rates = {Eigen::VectorXd::Zero(static_cast<Eigen::Index>(d))};
  } else {
    for (std::size_t j = 0; j < d; ++j) {
      if (package.basis.depends[j] && !system.parameters[j].rate().bounded()) {
        return fail("P depends on a parameter whose rate is unbounded");
      }
    }
    rates = RateVertices(package.basis, ScaleRates(system.parameters, sigma));
  }
  LyapunovLmiOptions lmi_options;
  lmi_options.form = LyapunovLmiOptions::Form::kFeasibility;
  lmi_options.decay_rate = decay;
  LyapunovLmi lmi;
  CertificateCheck c;
  try {
    lmi = BuildLyapunovLmi(A, package.basis, package.samples, rates, lmi_options);
    if (package.Z.size() != lmi.problem.lmis().size()) {
      return fail("the certificate has " + std::to_string(package.Z.size()) + " matrices, the rebuilt LMI " +
                  std::to_string(lmi.problem.lmis().size()) + " blocks");
    }
    c = CheckInfeasibilityCertificate(lmi.problem, package.Z, StabilityVerdictOptions());
  } catch (const InputError& e) {
    return fail(std::string("the certificate does not fit the system: ") + e.what());
  }
  check.passed = c.passed;
  check.margin = c.certified_radius;
  if (!c.passed) {
    return fail("the recorded certificate does not exclude the class at the " + std::to_string(package.samples.size()) +
                " recorded sample points: " + c.reason);
  }
  std::ostringstream s;
  s << "verified infeasible: no Lyapunov function of the class with a condition ratio below "
    << FormatNumber(c.certified_radius) << " exists at the " << package.samples.size() << " recorded sample point"
    << (package.samples.size() == 1 ? "" : "s") << " (certificate c = " << FormatNumber(c.constant) << ", "
    << lmi.problem.lmis().size() << " blocks)";
  if (c.passed && std::abs(c.certified_radius - package.infeasibility_radius) >
                      1e-9 * std::max(1.0, std::abs(c.certified_radius))) {
    return fail("the recorded infeasibility radius " + FormatNumber(package.infeasibility_radius) +
                " differs from the recomputed " + FormatNumber(c.certified_radius));
  }
  check.summary = s.str();
  return check;
}

}  // namespace

EvidenceCheck RecheckEvidence(const EvidencePackage& package, const EvidenceSystem& system) {
  EvidenceCheck check;
  auto fail = [&](const std::string& why) {
    check.passed = false;
    check.summary = "NOT verified: " + why;
    return check;
  };
  if (package.verdict != "feasible" && package.verdict != "infeasible") {
    return fail("the package records verdict '" + package.verdict + "': there is no certificate to re-check");
  }
  if (package.verdict == "infeasible" && package.Z.empty()) {
    return fail("the package records verdict 'infeasible' without its certificate (written by an older lpv)");
  }
  if (!system.A) return fail("no system");
  const MatrixFunction& A_given = *system.A;
  // The check runs in the scale-free form the certificate was found in
  // (problem_scaling.h). Any powers of two give an exact change of units, so
  // the recorded ones are only required to be powers of two: the check is
  // of the original system whatever they are.
  const ProblemScaling& scaling = package.scaling;
  auto power_of_two = [](double v) {
    int e = 0;
    return v > 0.0 && std::isfinite(v) && std::frexp(v, &e) == 0.5;
  };
  if (!power_of_two(scaling.time_scale)) return fail("the recorded time scale is not a power of two");
  if (scaling.state_scale.size() != 0 && scaling.state_scale.size() != A_given.rows()) {
    return fail("the recorded state scale does not match the number of states");
  }
  for (Eigen::Index i = 0; i < scaling.state_scale.size(); ++i) {
    if (!power_of_two(scaling.state_scale(i))) return fail("a recorded state scale is not a power of two");
  }
  const Eigen::VectorXd state = scaling.StateScale(A_given.rows());
  MatrixFunctionPtr scaled_a = RescaledFunction(A_given, state.cwiseInverse() / scaling.time_scale, state);
  if (!scaled_a) {
    if (!(state.array() == 1.0).all()) return fail("this system's A cannot be put in the recorded state scaling");
    scaled_a = Scaled(1.0 / scaling.time_scale, system.A);
  }
  const MatrixFunction& A = *scaled_a;
  const double sigma = scaling.time_scale;
  const double decay = package.decay / sigma;
  std::vector<Eigen::MatrixXd> scaled_p;
  for (const Eigen::MatrixXd& p : package.P) {
    if (p.rows() != A_given.rows() || p.cols() != A_given.rows()) {
      return fail("a P_k is not " + std::to_string(A_given.rows()) + " x " + std::to_string(A_given.rows()));
    }
    scaled_p.push_back(scaling.ToScaledLyapunov(p));
  }
  const std::size_t d = system.polytope ? system.vertices : system.parameters.size();
  if (A.dims() != d || package.basis.dims() != d) return fail("the system and the certificate disagree on the parameters");
  if (system.polytope != (package.polytope_vertices > 0) || (system.polytope && package.polytope_vertices != d)) {
    return fail("the recorded polytope vertex count does not match the model");
  }
  if (!system.polytope) {
    if (package.parameters.size() != d) return fail("the recorded parameters differ from the system's");
    for (std::size_t j = 0; j < d; ++j) {
      if (package.parameters[j] != system.parameters[j]) {
        return fail("the recorded parameter '" + package.parameters[j].name() + "' differs from the system's");
      }
    }
  }
  // The certificate's data.
  const Eigen::Index n = A_given.rows();
  const bool infeasible = package.verdict == "infeasible";
  if (package.basis.size() == 0 || (!infeasible && package.P.size() != package.basis.size())) {
    return fail("one P_k per basis term is required");
  }
  for (const Eigen::MatrixXd& P : package.P) {
    if (P.rows() != n || P.cols() != n || !P.allFinite() ||
        (P - P.transpose()).cwiseAbs().maxCoeff() > 1e-12 * std::max(1.0, P.cwiseAbs().maxCoeff())) {
      return fail("a P_k is not a finite symmetric " + std::to_string(n) + " x " + std::to_string(n) + " matrix");
    }
  }
  for (const auto& e : package.basis.exponents) {
    for (int k : e) {
      if (k < 0) return fail("negative exponent in the basis");
    }
  }
  for (const BasisFunction& f : package.basis.functions) {
    if (system.polytope || f.gradient.size() != d) return fail("basis functions apply to the box parameters only");
  }
  const auto nf = static_cast<Eigen::Index>(package.basis.functions.size());
  if ((package.basis.mix.size() > 0 || package.basis.shift.size() > 0) &&
      (package.basis.mix.rows() != nf || package.basis.mix.cols() != nf || package.basis.shift.size() != nf ||
       !package.basis.mix.allFinite() || !package.basis.shift.allFinite())) {
    return fail("the recorded mix and shift do not match the basis functions");
  }
  if (package.basis.scale.size() != static_cast<Eigen::Index>(d) || !(package.basis.scale.array() > 0.0).all() ||
      !package.basis.offset.allFinite()) {
    return fail("invalid basis coordinates");
  }
  const nlohmann::json& settings = package.document.at("settings");
  if (infeasible) return RecheckInfeasible(package, system, A, sigma, decay);
  WholeSetCheckOptions options;
  options.max_cells = settings.value("max_cells", options.max_cells);
  options.margin_fraction = settings.value("margin_fraction", options.margin_fraction);
  if (!(options.margin_fraction >= 0.0 && options.margin_fraction < 1.0) || options.max_cells < 1) {
    return fail("invalid recorded max_cells or margin_fraction");
  }
  const bool constant_p = package.basis.size() == 1 &&
                          std::all_of(package.basis.exponents[0].begin(), package.basis.exponents[0].end(),
                                      [](int k) { return k == 0; });
  const std::string convexity = CertificateGuaranteeName(CertificateGuarantee::kWholeSetConvexity);
  const std::string refinement = CertificateGuaranteeName(CertificateGuarantee::kWholeSetRefinement);
  const std::string polya = CertificateGuaranteeName(CertificateGuarantee::kWholeSetPolya);
  const std::string box_polya = CertificateGuaranteeName(CertificateGuarantee::kWholeSetBoxPolya);
  std::ostringstream s;
  if (package.guarantee == convexity) {
    if (!constant_p || !(system.polytope || system.vertex_convexity)) {
      return fail("a vertex-convexity guarantee needs a constant P and an A affine on a polytope or multi-affine on the box");
    }
    const std::vector<Eigen::VectorXd> vertices =
        system.polytope ? SimplexVertices(d) : BoxCorners(system.parameters);
    const VertexCheck vertex = CheckAtVertices(A, vertices, scaled_p[0], decay);
    check.passed = vertex.passed;
    check.margin = sigma * vertex.margin;
    s << " at " << vertices.size() << " vertices (vertex convexity): margin " << FormatNumber(check.margin);
  } else if (package.guarantee == refinement && !system.polytope) {
    LyapunovBasis basis = package.basis;
    for (std::size_t j = 0; j < d; ++j) {
      if (basis.depends[j] && !system.parameters[j].rate().bounded()) {
        return fail("P depends on a parameter whose rate is unbounded");
      }
    }
    const std::vector<Eigen::VectorXd> rates = RateVertices(basis, ScaleRates(system.parameters, sigma));
    if (package.axes.size() != d) return fail("the recorded axes do not match the parameters");
    Eigen::VectorXd lo(static_cast<Eigen::Index>(d)), hi(static_cast<Eigen::Index>(d));
    for (std::size_t j = 0; j < d; ++j) {
      lo(static_cast<Eigen::Index>(j)) = system.parameters[j].min();
      hi(static_cast<Eigen::Index>(j)) = system.parameters[j].max();
    }
    const WholeSetCheck w = CheckWholeSet(A, basis, scaled_p, rates, decay, lo, hi, package.axes, options);
    check.passed = w.outcome == WholeSetCheck::Outcome::kCertified;
    check.margin = sigma * w.margin;
    check.cells = w.cells;
    s << " over the whole box: " << WholeSetOutcomeName(w.outcome) << ", " << w.cells << " cells, margin >= "
      << FormatNumber(check.margin) << " (in the recorded units), P >= " << FormatNumber(w.p_min) << " I";
  } else if (package.guarantee == polya && system.polytope) {
    std::vector<Eigen::MatrixXd> vertices;
    for (const Eigen::VectorXd& e : SimplexVertices(d)) vertices.push_back(A.Evaluate(e));
    int degree = 0;
    for (int e : package.basis.exponents.front()) degree += e;
    if (HomogeneousExponents(d, degree) != package.basis.exponents) {
      return fail("the basis is not the homogeneous monomials of one degree");
    }
    // The weights' rate bound is the model's, not the document's.
    if (degree >= 1 && !std::isfinite(system.simplex_rate)) {
      return fail("P depends on the weights but the model's simplex_rate is unbounded");
    }
    const double nu = degree >= 1 ? system.simplex_rate / sigma : 0.0;
    // The model's rate bound, not the document's; the slack in the scaled
    // coordinates like P.
    SimplexRateSlack slack;
    if (package.has_rate_slack) {
      slack.nu = nu;
      for (const Eigen::MatrixXd& q : package.rate_slack.Q) {
        if (q.rows() != A.rows() || q.cols() != A.rows()) return fail("a rate slack matrix has the wrong size");
        slack.Q.push_back(scaling.ToScaledLyapunov(q));
      }
      for (const Eigen::MatrixXd& z : package.rate_slack.Z) {
        if (z.rows() != A.rows() || z.cols() != A.rows()) return fail("a rate slack matrix has the wrong size");
        slack.Z.push_back(scaling.ToScaledLyapunov(z));
      }
      for (const auto& xj : package.rate_slack.X) {
        slack.X.emplace_back();
        for (const Eigen::MatrixXd& x : xj) {
          if (x.rows() != A.rows() || x.cols() != A.rows()) return fail("a rate slack matrix has the wrong size");
          slack.X.back().push_back(scaling.ToScaledLyapunov(x));
        }
      }
    }
    PolyaCheck p;
    try {
      p = CheckPolyaCertificate(vertices, degree, scaled_p, settings.value("polya_order", 0), decay,
                                package.has_rate_slack ? std::vector<Eigen::VectorXd>{} : SimplexRateVertices(d, nu),
                                package.has_rate_slack ? &slack : nullptr);
    } catch (const std::invalid_argument& e) {
      return fail(std::string("the certificate does not fit the model: ") + e.what());
    }
    check.passed = p.passed;
    check.margin = sigma * p.margin;
    s << " by " << p.coefficients << " Polya coefficients: margin " << FormatNumber(p.margin);
  } else if (package.guarantee == box_polya && !system.polytope) {
    if (system.polynomial.empty()) return fail("Bernstein coefficient conditions need a polynomial A over the box");
    if (!package.basis.functions.empty()) return fail("Bernstein coefficient conditions take no basis functions");
    for (std::size_t j = 0; j < d; ++j) {
      if (package.basis.depends[j] && !system.parameters[j].rate().bounded()) {
        return fail("P depends on a parameter whose rate is unbounded");
      }
    }
    const int order = settings.value("polya_order", 0);
    if (order < 0 || order > 12) return fail("invalid recorded polya_order");
    std::vector<PolynomialTerm> terms = system.polynomial;
    for (PolynomialTerm& t : terms) t.coefficient = (state.cwiseInverse() / sigma).asDiagonal() * t.coefficient * state.asDiagonal();
    const ParameterSet scaled_parameters = ScaleRates(system.parameters, sigma);
    const BoxPolyaData data = BuildBoxPolyaData(terms, scaled_parameters, package.basis, order, decay,
                                                RateVertices(package.basis, scaled_parameters));
    const BoxPolyaCheck p = CheckBoxPolyaCertificate(data, scaled_p);
    check.passed = p.passed;
    check.margin = sigma * p.margin;
    s << " by " << p.coefficients << " Bernstein coefficients over the box: margin " << FormatNumber(p.margin);
  } else {
    return fail("the guarantee '" + package.guarantee + "' does not apply to this system");
  }
  // The recomputation is deterministic: the recorded margin must be it.
  if (check.passed && std::abs(check.margin - package.margin) > 1e-9 * std::max(1.0, std::abs(check.margin))) {
    return fail("the recorded margin " + FormatNumber(package.margin) + " differs from the recomputed " +
                FormatNumber(check.margin));
  }
  check.summary = (check.passed ? "verified" : "NOT verified") + s.str();
  return check;
}

}  // namespace lpv
