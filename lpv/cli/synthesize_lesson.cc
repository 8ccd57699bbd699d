// `lpv synthesize lesson [--nodes 0,0.5,1] [--rate 0.9] [--lyapunov C]
//  [--decay A] [--effort MU] [--damping Z] [--max-frequency W]
//  [--table-out T.json] [--solver ipopt|csdp]
//  [--json]`: issue 6 item 3 end to end on the lesson's plant (§4.1, §10):
//  1. synthesis of u = -K(rho) x + Kr(rho) r by LMIs on the linearised axis
//     A(rho), Bu(rho) (lesson_lpv.h, g = 1 / (1 + 0.8 rho) exact) over
//     rho in [0, 1] at |rho'| <= rate, with the decay rate imposed
//     uniformly (default 1 /s: the coordinated design of §4), Kr for unit
//     DC gain to the position at every node;
//  2. the synthesised table certified as the runtime interpolates it, and
//     the lesson's pole-placement table certified the same way (same class,
//     rate and decay);
//  3. both tables run through the lesson's scenario (conditioner, runtime
//     controller, |u| <= 8, the nonlinear plant with its cubic term) with
//     CVODE (BDF, rtol 1e-8), metrics side by side.
// --json prints "synthesized" and "lesson", each {"verdict",
// "certified_decay_rate", "guarantee", "nodes", "K", "Kr",
// "rms_error", "peak_error", "peak_control", "saturation_time",
// "status", "certificate"}, plus "verdict", "dense_check", "lmi_margin",
// "region" (with --damping or --max-frequency), "rate", "decay", "solves",
// "summary".
#include <cmath>
#include <iostream>
#include <limits>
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
#include "lpv/sim/cvode_factory.h"
#include "lpv/synthesis/synthesis.h"
#include "examples/lesson/lesson_axis.h"
#include "examples/lesson/lesson_design.h"
#include "examples/lesson/lesson_lpv.h"
#include "examples/lesson/lesson_scenario.h"

namespace lpv::cli {

namespace {

using Json = nlohmann::ordered_json;

struct TableRun {
  std::shared_ptr<const GainTable> table;
  CertifyReport certificate;
  SimulationResult simulation;
};

SimulationResult Simulate(const std::shared_ptr<const GainTable>& table) {
  lesson::LessonScenarioOptions o;
  o.table = table;
  o.record = false;
  const std::unique_ptr<Integrator> cvode = MakeCvodeIntegrator(CvodeOptions{});
  return lesson::RunLessonScenario(o, *cvode);
}

Json RunJson(const TableRun& r) {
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

void PrintRun(const char* name, const TableRun& r) {
  const TrackingMetrics& m = r.simulation.metrics;
  std::cout << "  " << name << " (" << r.table->grid().size() << " nodes): " << VerdictName(r.certificate.verdict)
            << " (" << CertificateGuaranteeName(r.certificate.guarantee) << ", certified decay "
            << FormatNumber(r.certificate.certified_decay_rate) << " 1/s); CVODE run: RMS error "
            << FormatNumber(m.rms_error) << ", peak |e| " << FormatNumber(m.peak_error) << ", peak |u| "
            << FormatNumber(m.peak_control) << ", saturated " << FormatNumber(m.saturation_time) << " s"
            << (r.simulation.status == SimulationStatus::kCompleted ? "" : " (integration failed)") << "\n";
  for (std::size_t i = 0; i < r.table->grid().size(); ++i) {
    const GainNode& n = r.table->node(i);
    std::cout << "    rho=" << r.table->grid().axis(0).points[i] << ": k1 " << FormatNumber(n.K(0, 0)) << ", k2 "
              << FormatNumber(n.K(0, 1)) << ", kr " << FormatNumber(n.Kr(0, 0)) << "\n";
  }
}

}  // namespace

int RunSynthesizeLesson(const ParsedOptions& parsed) {
  std::vector<double> nodes = lesson::DefaultLessonNodes();
  if (auto text = parsed.Text("--nodes")) {
    nodes = ParseNumberList("synthesize lesson", "--nodes", *text);
    lesson::ValidateLessonNodes(nodes, "synthesize lesson: --nodes '" + *text + "'");
  }
  const double rate = parsed.Number("--rate").value_or(lesson::kScheduleRateLimit);
  SynthesisOptions options = ParseSynthesisOptions(parsed, 1.0);
  const GainTable design = lesson::MakeLessonGainTable(nodes);
  options.tracked_output = Eigen::MatrixXd(1, 2);
  options.tracked_output << 1.0, 0.0;  // the position
  options.references = design.references();
  std::unique_ptr<LmiSolver> solver = MakeNamedSolver(parsed.Text("--solver").value_or("ipopt"));
  const ParameterSet parameters = lesson::LessonParameters(rate, nodes);
  const SynthesisReport r = Synthesize(lesson::LessonStateMatrix(), lesson::LessonInputMatrix(), parameters,
                                       design.states(), design.inputs(), "lesson axis", *solver, options);
  if (auto out = parsed.Text("--table-out")) {
    if (!r.table) ThrowInputError(*out, "--table-out", "no table: the synthesis did not produce a controller");
    r.table->Save(*out);
  }
  std::vector<std::pair<const char*, TableRun>> runs;
  if (r.table) runs.push_back({"synthesised table", {r.table, r.closed_loop, Simulate(r.table)}});
  {
    CertifyOptions certify = options.certify;
    certify.lyapunov = options.lyapunov;
    certify.decay_rate = options.decay_rate;
    auto table = std::make_shared<const GainTable>(design);
    const CertifyReport c = Certify(*lesson::LessonClosedLoop(design), parameters, *solver, certify);
    runs.push_back({"lesson's pole-placement table", {table, c, Simulate(table)}});
  }
  if (parsed.Flag("--json")) {
    Json j;
    j["verdict"] = VerdictName(r.verdict);
    if (r.table) j["synthesized"] = RunJson(runs.front().second);
    j["lesson"] = RunJson(runs.back().second);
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
  std::cout << "synthesize lesson (|rho'| <= " << FormatNumber(rate) << " /s, decay " << FormatNumber(options.decay_rate)
            << " /s, " << options.lyapunov.ToString() << " Y, W): " << r.summary << "\n";
  for (const auto& [name, run] : runs) PrintRun(name, run);
  return 0;
}

}  // namespace lpv::cli
