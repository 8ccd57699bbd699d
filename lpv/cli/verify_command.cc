// `lpv verify DIR [--json]`: re-verifies an evidence package written by
// `lpv certify ... --evidence DIR` (or `lpv synthesize FILE ... --evidence
// DIR`: the synthesised table's certificate) without solving any LMI
// (lpv::ReadEvidence checks every file's SHA-256; lpv::RecheckEvidence
// re-checks the recorded certificate against the system rebuilt from the
// copied model file, or from a registered plant's copied gain table, `lesson`).
//
// Prints "verified: ..." or "NOT verified: ..."; --json prints "verified"
// (bool), "summary", "recorded_verdict", "recorded_margin", "margin"
// (recomputed; for an infeasible verdict the certified radius, also as
// "infeasibility_radius"), "cells", "subject", "files" (names and checksums).
// Both feasible and infeasible verdicts are re-checked.
// Exit status (one contract): 0 when the package checks out; 3 when it
// does not (a certificate that fails, a checksum mismatch, a recorded
// verdict with no certificate); 2 for a missing or malformed package. The
// checksums are stored in evidence.json, which is not signed: they catch
// corrupted or swapped inputs; the printed digest of evidence.json is what
// to compare with a copy kept elsewhere.
#include <cmath>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>

#include "lpv/analysis/certify.h"
#include "lpv/analysis/closed_loop.h"
#include "lpv/analysis/evidence.h"
#include "lpv/cli/commands.h"
#include "lpv/cli/option_parser.h"
#include "lpv/core/error.h"
#include "lpv/core/internal/json_values.h"
#include "lpv/core/input_file.h"
#include "lpv/core/sha256.h"
#include "lpv/model/problem_file.h"
#include "lpv/schedule/gain_table.h"
#include "lpv/plant/plant_workflows.h"

namespace lpv::cli {

namespace {

// The system of the package, rebuilt from its copied files and the model's
// own data (never from the editable document).
EvidenceSystem RebuildSystem(const EvidencePackage& package, const std::string& dir) {
  EvidenceSystem system;
  if (const RegisteredPlant* plant = FindPlant(package.subject)) {
    const GainTable table = GainTable::FromJson(package.File("table.json"), dir + "/table.json");
    const std::string path = dir + "/evidence.json";
    const nlohmann::json& data =
        internal::RequireObject(internal::RequireKey(package.document, "subject_data", path, ""), path, "subject_data");
    const nlohmann::json& list =
        internal::RequireList(internal::RequireKey(data, "nodes", path, "subject_data"), path, "subject_data.nodes");
    std::vector<double> nodes;
    for (std::size_t k = 0; k < list.size(); ++k) {
      nodes.push_back(internal::ReadNumber(list[k], path, "subject_data.nodes[" + std::to_string(k) + "]"));
    }
    const double rate = internal::ReadNumber(internal::RequireKey(data, "rate", path, "subject_data"), path,
                                             "subject_data.rate");
    if (table.grid().dims() != 1 || table.grid().axis(0).points != nodes) {
      ThrowInputError(dir, "table.json", "the table's nodes differ from the recorded nodes");
    }
    system.A = PlantClosedLoop(*plant, table);
    system.parameters = plant->parameters(rate, nodes);
    return system;
  }
  if (package.subject == "file" || package.subject == "file+table") {
    const LpvProblem problem = ParseProblem(package.File("model.json"), dir + "/model.json");
    const LpvModel& model = problem.model;
    if (package.subject == "file+table") {
      const GainTable table = GainTable::FromJson(package.File("table.json"), dir + "/table.json");
      system.A = ClosedLoopFunction(model, table, dir + "/model.json");
      system.parameters = model.parameters();
      return system;
    }
    if (model.scheduling() == LpvModel::Scheduling::kSimplex) {
      system.polytope = true;
      system.vertices = model.n_vertices();
      const RateBound r = model.simplex_rate();
      system.simplex_rate = r.bounded() ? std::max(std::abs(r.lower()), std::abs(r.upper()))
                                        : std::numeric_limits<double>::infinity();
      system.A = WeightFunction(model.a(), model.n_vertices());
      return system;
    }
    system.parameters = model.parameters();
    system.vertex_convexity = IsMultiAffine(model.a());
    if (model.a().form() == ParameterMatrix::Form::kPolynomial) system.polynomial = model.a().terms();
    if (model.a().form() == ParameterMatrix::Form::kConstant) {
      system.polynomial = {{std::vector<int>(model.parameters().size(), 0), model.a().matrices().front()}};
    }
    system.A = MakeFunction(model.a(), model.parameters().size());
    return system;
  }
  ThrowInputError(dir, "subject", "expected \"file\", \"file+table\" or a registered plant (" + PlantNameList() + ")", package.subject);
}

}  // namespace

int RunVerify(const Args& args) {
  const ParsedOptions parsed(args, Command("verify"));
  parsed.RequirePositional(1, "DIR");
  const std::string& dir = parsed.positional()[0];
  const bool json = parsed.Flag("--json");
  EvidencePackage package;
  EvidenceCheck check;
  bool readable = true;
  try {
    package = ReadEvidence(dir);
  } catch (const ChecksumMismatch& e) {
    // The package exists and is well formed but a copied input changed: it
    // does not check out (exit 3), like a certificate that fails.
    readable = false;
    check.summary = std::string("NOT verified: ") + e.what();
  }
  if (readable) {
    // Feasible and infeasible verdicts are re-checked; anything else
    // (unknown) has no certificate and does not pass.
    check = RecheckEvidence(package, RebuildSystem(package, dir));
  }
  const std::string digest = Sha256Hex(ReadInputFile(dir + "/evidence.json", "evidence document"));
  const int status = check.passed ? 0 : kExitNotCertified;
  if (json) {
    nlohmann::ordered_json j;
    j["verified"] = check.passed;
    j["summary"] = check.summary;
    j["recorded_verdict"] = readable ? nlohmann::ordered_json(package.verdict) : nlohmann::ordered_json(nullptr);
    j["recorded_margin"] = readable ? nlohmann::ordered_json(package.margin) : nlohmann::ordered_json(nullptr);
    j["margin"] = check.margin;
    if (readable && package.verdict == "infeasible") j["infeasibility_radius"] = check.margin;
    j["cells"] = check.cells;
    j["subject"] = readable ? nlohmann::ordered_json(package.subject) : nlohmann::ordered_json(nullptr);
    j["evidence_sha256"] = digest;
    nlohmann::ordered_json files = nlohmann::ordered_json::array();
    for (const EvidenceFile& f : package.files) files.push_back({{"name", f.name}, {"sha256", Sha256Hex(f.bytes)}});
    j["files"] = files;
    std::cout << j.dump() << "\n";
    return status;
  }
  if (readable) {
    std::cout << "verify " << dir << ": checksums of " << package.files.size() << " file"
              << (package.files.size() == 1 ? "" : "s") << " match; " << check.summary << "\n";
    std::cout << "  recorded: verdict " << package.verdict << ", margin " << package.margin << "\n";
  } else {
    std::cout << "verify " << dir << ": " << check.summary << "\n";
  }
  // The checksums live in evidence.json itself: they catch corrupted or
  // swapped inputs, not a forged package; compare this digest with a copy
  // of it kept elsewhere.
  std::cout << "  evidence.json sha256 " << digest << "\n";
  return status;
}

}  // namespace lpv::cli
