// `lpv synthesize PLANT [--nodes LIST] [--rate NU] [--lyapunov C]
//  [--decay A] [--effort MU] [--damping Z] [--max-frequency W]
//  [--table-out T.json] [--solver ipopt|csdp] [--json]` for a registered
// plant (`lesson`: issue 6 item 3 end to end on the lesson's plant, §4.1,
// §10), by lpv::SynthesizePlantTable:
//  1. synthesis of u = -K(rho) x + Kr(rho) r by LMIs on the plant's
//     linearisation A(rho), Bu(rho) over its envelope at |rho'| <= rate,
//     with the decay rate imposed uniformly (default 1 /s: the coordinated
//     design of §4), Kr for unit DC gain to the tracked output at every node;
//  2. the synthesised table certified as the runtime interpolates it, and
//     the plant's design table certified the same way (same class, rate
//     and decay);
//  3. both tables run through the plant's scenario with CVODE (BDF,
//     default tolerances), metrics side by side.
// --json prints "synthesized" and the plant's name ("lesson"), each
// {"verdict", "certified_decay_rate", "guarantee", "nodes", "K", "Kr",
// "rms_error", "peak_error", "peak_control", "saturation_time", "status",
// "certificate"}, plus "verdict", "dense_check", "lmi_margin", "region"
// (with --damping or --max-frequency), "rate", "decay", "solves", "summary".
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "lpv/analysis/certify.h"
#include "lpv/analysis/certify_json.h"
#include "lpv/cli/certify_support.h"
#include "lpv/cli/commands.h"
#include "lpv/cli/number_parsing.h"
#include "lpv/core/error.h"
#include "lpv/plant/plant_synthesis.h"
#include "lpv/sim/cvode_factory.h"

namespace lpv::cli {

namespace {

using Json = nlohmann::ordered_json;

Json RunJson(const PlantTableRun& r) {
  Json j;
  j["verdict"] = VerdictName(r.certificate.verdict);
  j["certified_decay_rate"] = r.certificate.certified_decay_rate;
  j["guarantee"] = CertificateGuaranteeName(r.certificate.guarantee);
  j["nodes"] = r.table->grid().axis(0).points;
  Json K = Json::array(), Kr = Json::array();
  for (const GainNode& n : r.table->nodes()) {
    K.push_back(MatrixJson(n.K));
    Kr.push_back(MatrixJson(n.Kr));
  }
  j["K"] = K;
  j["Kr"] = Kr;
  const TrackingMetrics& m = r.simulation.metrics;
  j["status"] = r.simulation.status == SimulationStatus::kCompleted ? "completed" : "integration_failed";
  j["rms_error"] = m.rms_error;
  j["peak_error"] = m.peak_error;
  j["peak_control"] = m.peak_control;
  j["saturation_time"] = m.saturation_time;
  j["certificate"] = r.certificate.summary;
  return j;
}

}  // namespace

int RunSynthesizePlant(const ParsedOptions& parsed, const RegisteredPlant& plant) {
  const std::string source = "synthesize " + plant.name;
  const std::vector<double> nodes = ParsePlantNodes(parsed, plant, source);
  const double rate = parsed.Number("--rate").value_or(plant.default_rate);
  const SynthesisOptions options = ParseSynthesisOptions(parsed, 1.0);
  std::unique_ptr<LmiSolver> solver = MakeNamedSolver(parsed.Text("--solver").value_or("ipopt"));
  const PlantSynthesisReport report = SynthesizePlantTable(
      plant, nodes, rate, options, *solver, [] { return MakeCvodeIntegrator(CvodeOptions{}); });
  const SynthesisReport& r = report.synthesis;
  if (auto out = parsed.Text("--table-out")) {
    if (!r.table) ThrowInputError(*out, "--table-out", "no table: the synthesis did not produce a controller");
    r.table->Save(*out);
  }
  if (parsed.Flag("--json")) {
    Json j;
    j["verdict"] = VerdictName(r.verdict);
    if (const PlantTableRun* s = report.synthesized()) j["synthesized"] = RunJson(*s);
    j[plant.name] = RunJson(report.design());
    j["dense_check"] = {{"passed", r.dense.passed}, {"points", r.dense.points}, {"worst_abscissa", r.dense.worst_abscissa},
                        {"worst_margin", r.dense.worst_margin}};
    j["lmi_margin"] = r.margin;
    if (r.region.checked) j["region"] = RegionJson(r.region);
    j["rate"] = rate;
    j["decay"] = options.decay_rate;
    j["solves"] = r.solves;
    j["summary"] = r.summary;
    std::cout << j.dump() << "\n";
    return 0;
  }
  std::cout << report.FullReport();
  return 0;
}

}  // namespace lpv::cli
