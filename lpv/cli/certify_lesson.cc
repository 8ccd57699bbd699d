// `lpv certify lesson [--nodes 0,0.5,1] [--rate 0.9] [--lyapunov C]
//  [--no-search] [certify options] [--json]`: the product's main job on the
// lesson's example (§4.1, §5.1, §6): the 3-node pole-placement table, the
// true interpolated closed loop A(rho) - Bu(rho) K(rho) (K interpolated as
// the runtime does, cross terms included), certified over rho in [0, 1] at
// the schedule filter's rate bound |rho'| <= 0.9, for each Lyapunov class
// (constant, affine, poly:2 unless --lyapunov names one), with the largest
// certified rate of each class (lpv::Search, unless --no-search), the
// frozen modes at the nodes and the loop-at-input margins.
#include <cmath>
#include <iostream>
#include <optional>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "lpv/analysis/certify.h"
#include "lpv/analysis/certify_json.h"
#include "lpv/analysis/closed_loop.h"
#include "lpv/core/error.h"
#include "lpv/core/text_table.h"
#include "lpv/analysis/evidence.h"
#include "lpv/analysis/search.h"
#include "lpv/analysis/table_certification.h"
#include "lpv/analysis/table_loop_certification.h"
#include "lpv/cli/certify_support.h"
#include "lpv/cli/number_parsing.h"
#include "examples/lesson/lesson_axis.h"
#include "examples/lesson/lesson_design.h"
#include "examples/lesson/lesson_lpv.h"

namespace lpv::cli {

namespace {

using Json = nlohmann::ordered_json;

}  // namespace

int RunCertifyLesson(const ParsedOptions& parsed, const Args& args) {
  std::vector<double> nodes = lesson::DefaultLessonNodes();
  if (auto text = parsed.Text("--nodes")) {
    nodes = ParseNumberList("certify lesson", "--nodes", *text);
    lesson::ValidateLessonNodes(nodes, "certify lesson: --nodes '" + *text + "'");
  }
  const double rate = parsed.Number("--rate").value_or(lesson::kScheduleRateLimit);
  const CertifySetup setup = ParseCertifySetup(parsed);
  if (setup.options.box_conditions == CertifyOptions::BoxConditions::kPolya) {
    throw UsageError{"--whole-set polya needs a polynomial A; the lesson's loop (rational in rho, with an "
                     "interpolated gain table) is certified by the cell refinement"};
  }
  std::vector<LyapunovClass> classes;
  if (parsed.Has("--lyapunov")) {
    classes.push_back(setup.options.lyapunov);
  } else {
    for (const char* c : {"constant", "affine", "poly:2"}) classes.push_back(LyapunovClass::Parse(c));
  }
  const bool search = !parsed.Flag("--no-search");

  // The lesson's pole-placement table at the nodes, or a table of the
  // user's over the same plant (as `lpv simulate lesson --table`).
  std::optional<GainTable> given;
  if (auto path = parsed.Text("--table")) {
    if (parsed.Has("--nodes")) throw UsageError{"--nodes and --table exclude each other (the table has its nodes)"};
    given = GainTable::Load(*path);
    if (given->grid().dims() != 1 || given->nodes().front().K.rows() != 1 || given->nodes().front().K.cols() != 2) {
      ThrowInputError(*path, "grid", "the lesson's plant needs a table over one parameter (rho) with a 1 x 2 K");
    }
    nodes = given->grid().axis(0).points;
    lesson::ValidateLessonNodes(nodes, *path);
  }
  const GainTable table = given ? *given : lesson::MakeLessonGainTable(nodes);
  const ParameterSet parameters = lesson::LessonParameters(rate, nodes);
  std::unique_ptr<LmiSolver> solver = MakeNamedSolver(setup.solver);
  TableLoopCertificationOptions loop_options;
  loop_options.certify = setup.options;
  loop_options.classes = classes;
  loop_options.search_rates = search;
  const TableLoopCertificationReport loop = CertifyTableLoop(lesson::LessonStateMatrix(), lesson::LessonInputMatrix(),
                                                             table, parameters, *solver, loop_options);
  const std::vector<TableLoopClassResult>& results = loop.classes;
  const TableMarginReport& margins = loop.margins;
  const CertifyReport& first = results.front().report;
  if (auto dir = parsed.Text("--evidence")) {
    // The package records the first class's certificate at the rate bound.
    EvidenceRequest request;
    request.command = CommandLine("certify", args);
    request.subject = "lesson";
    request.files.push_back({"table.json", table.ToJson()});
    request.settings = {{"solver", first.solver}};
    request.subject_data = {{"nodes", nodes}, {"rate", rate}};
    CertifyOptions options = setup.options;
    options.lyapunov = first.lyapunov;
    WriteEvidence(*dir, request, first, options, parameters, first.axes, 0);
  }

  if (parsed.Flag("--json")) {
    Json j;
    j["problem"] = "lesson";
    j["nodes"] = nodes;
    j["rate"] = rate;
    j["verdict"] = VerdictName(first.verdict);
    j["margin"] = first.margin;
    j["frozen"] = first.frozen.stable ? "stable" : "unstable";
    Json list = Json::array();
    for (const TableLoopClassResult& r : results) {
      Json c;
      c["lyapunov"] = r.report.lyapunov.ToString();
      c["verdict"] = VerdictName(r.report.verdict);
      c["margin"] = r.report.margin;
      c["guarantee"] = CertificateGuaranteeName(r.report.guarantee);
      c["certified_decay_rate"] = r.report.certified_decay_rate;
      c["seconds"] = r.report.solve_seconds;
      if (r.searched) {
        c["max_rate"] = r.search.has_certified ? Json(r.search.certified) : Json(nullptr);
        c["bracket"] = Json::array({r.search.has_certified ? Json(r.search.certified) : Json(nullptr),
                                    r.search.has_not_certified ? Json(r.search.not_certified) : Json(nullptr)});
        c["evaluations"] = r.search.evaluations;
        c["rate_independent"] = r.search.rate_independent;
      }
      list.push_back(c);
    }
    j["classes"] = list;
    Json node_list = Json::array();
    for (std::size_t i = 0; i < first.frozen.nodes.size(); ++i) {
      const FrozenPointReport& p = first.frozen.nodes[i];
      Json n;
      n["rho"] = p.rho(0);
      n["damping"] = p.min_damping;
      n["natural_frequency"] = p.modes.front().natural_frequency;
      n["spectral_abscissa"] = p.spectral_abscissa;
      if (i < margins.nodes.size()) {
        n["gain_margin"] = NumberOrNull(margins.nodes[i].margins[0].gain_margin);
        n["phase_margin_deg"] = NumberOrNull(margins.nodes[i].margins[0].phase_margin_deg);
        n["margins"] = LoopMarginsJson(margins.nodes[i].margins[0]);
      }
      node_list.push_back(n);
    }
    j["node_modes"] = node_list;
    j["loop_margins"] = TableMarginJson(margins);
    j["certificate"] = CertifyReportJson(first, setup.options.decay_rate);
    std::cout << j.dump() << "\n";
    return 0;
  }

  std::cout << "certify lesson: nodes";
  for (double n : nodes) std::cout << " " << n;
  std::cout << ", |rho'| <= " << rate << " 1/s, rho in [0, 1]\n"
            << "  closed loop A(rho) - Bu(rho) K(rho), K interpolated over the nodes as the runtime does\n";
  std::ostringstream at;
  at << "at |rho'| <= " << rate;
  std::cout << loop.FullReport(at.str());
  return 0;
}

}  // namespace lpv::cli
