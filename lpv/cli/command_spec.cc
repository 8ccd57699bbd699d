#include "lpv/cli/command_spec.h"

#include <cmath>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>

#include "lpv/analysis/certify.h"
#include "lpv/analysis/l2_gain.h"
#include "lpv/analysis/quadratic_stability.h"
#include "lpv/analysis/search.h"
#include "lpv/analysis/whole_set_check.h"
#include "lpv/core/error.h"
#include "lpv/falsify/falsifier.h"
#include "lpv/falsify/rate_brackets.h"
#include "lpv/sim/cvode_factory.h"
#include "lpv/synthesis/gain_interpolation.h"
#include "lpv/synthesis/synthesis.h"
#include "lpv/trim/trim.h"
#include "examples/lesson/lesson_axis.h"

namespace lpv::cli {

namespace {

using Kind = OptionSpec::Kind;
constexpr double kInf = std::numeric_limits<double>::infinity();

OptionSpec Flag(std::string name, std::string help) {
  OptionSpec o;
  o.name = std::move(name);
  o.kind = Kind::kFlag;
  o.help = std::move(help);
  return o;
}

OptionSpec Text(std::string name, std::string value, std::string help, std::vector<std::string> choices = {}) {
  OptionSpec o;
  o.name = std::move(name);
  o.kind = Kind::kText;
  o.value_name = std::move(value);
  o.help = std::move(help);
  o.choices = std::move(choices);
  return o;
}

OptionSpec Number(std::string name, std::string value, std::string help, double min, double max,
                  bool min_open = false) {
  OptionSpec o = Text(std::move(name), std::move(value), std::move(help));
  o.kind = Kind::kNumber;
  o.min = min;
  o.max = max;
  o.min_open = min_open;
  return o;
}

OptionSpec Integer(std::string name, std::string value, std::string help, double min, double max) {
  OptionSpec o = Number(std::move(name), std::move(value), std::move(help), min, max);
  o.kind = Kind::kInteger;
  return o;
}

std::string N(double v) { return FormatNumber(v); }

// The catalogue: one definition per option name, whichever commands take it.
const std::map<std::string, OptionSpec>& Catalogue() {
  static const std::map<std::string, OptionSpec> catalogue = [] {
    std::map<std::string, OptionSpec> c;
    auto add = [&c](OptionSpec o) { c.emplace(o.name, std::move(o)); };
    add(Flag("--json", "print one JSON object on standard output instead of the report for people"));
    add(Flag("--quiet", "no progress lines on standard error"));
    add(Text("--lyapunov", "CLASS",
             "Lyapunov function class: constant, affine, poly:G (polynomial of degree G) or basis:F1,F2,... "
             "(P = P0 + sum f_k(rho) P_k with expressions f_k of the parameters)"));
    add(Number("--decay", "A", "decay rate to certify or impose [1/s]: V decreases like exp(-2 A t)", 0.0, 1e6));
    add(Number("--condition-bound", "K", "condition bound kappa of the margin form, I/kappa <= P <= I", 1.0, kInf, true));
    add(Text("--solver", "NAME", "LMI backend", {"ipopt", "csdp"}));
    add(Integer("--max-cells", "N", "cells the whole-set refinement may visit before it gives up", 1, 1e8));
    add(Integer("--polya", "D", "Polya / Bernstein degree elevation of the whole-set conditions", 0, 12));
    add(Text("--whole-set", "METHOD",
             "how the certificate is made to hold between samples: cell refinement, or Bernstein (Polya) "
             "coefficient conditions for a polynomial A on a box",
             {"refinement", "polya"}));
    add(Text("--rate-term", "FORM", "the rate term of a homogeneous P(alpha) on a polytope", {"auto", "vertices", "slack"}));
    add(Integer("--max-scalars", "M", "refuse, before building it, an LMI with more than M scalar unknowns of the Lyapunov function (n = 50 states with a constant P: 1275)", 1, 1e8));
    add(Flag("--no-nested", "do not try the poorer Lyapunov classes first"));
    add(Text("--table", "T.json", "an lpv-gain-table/1 file: the loop is A - Bu K with K interpolated as the runtime does"));
    add(Text("--evidence", "DIR", "write an evidence package (inputs with SHA-256, settings, versions, certificate) "
                                  "for `lpv verify DIR`"));
    add(Text("--nodes", "LIST", "a registered plant's design nodes, comma-separated, increasing, inside its envelope (lesson: in [0, 1], e.g. 0,0.5,1)"));
    add(Number("--rate", "NU", "rate bound |d rho/dt| <= NU [1/s]", 0.0, 1e6));
    add(Flag("--no-search", "certify at the given rate only, without searching the largest certified rate"));
    add(Text("--over", "TARGET",
             "what to maximise: rate (every parameter's rate bound), rate:NAME, range:NAME (scaling of NAME's "
             "range about its nominal value) or decay"));
    add(Number("--tol", "T", "relative width of the final bracket", 0.0, 0.5, true));
    add(Number("--trim-tol", "T", "largest residual |f| and condition violation of a trim, relative to max(1, |(x, u)|)",
               0.0, 1e-2, true));
    add(Integer("--max-evaluations", "N", "certifications the bisection may run", 1, 1000));
    add(Flag("--no-warm-start", "start every margin solve cold (to compare)"));
    add(Integer("--refinement-steps", "N", "bisection steps of the slack after a cell-refinement certificate", 0, 40));
    add(Number("--horizon", "T", "simulated horizon of the confirming CVODE run [s]", 0.0, 1e9, true));
    add(Integer("--waypoints", "K", "largest number of waypoints per period of the searched schedules", 1, 8));
    add(Integer("--starts", "N", "seeded random starts per number of waypoints", 0, 10000));
    add(Integer("--seed", "S", "seed of the random starts", 0, 9007199254740992.0));
    add(Text("--csv", "FILE", "write a CSV file"));
    add(Text("--amplitudes", "LIST", "initial-state amplitudes of the nonlinear loop, comma-separated"));
    add(Integer("--refine", "N", "CVODE simulations to optimise the schedule on the nonlinear loop itself", 0, 100000));
    add(Text("--classes", "'C1;C2;...'", "Lyapunov classes to bracket, separated by ';'"));
    add(Integer("--threads", "N", "worker threads", 1, 256));
    add(Text("--shard", "i/N", "run shard i of N (1 <= i <= N) of the campaign's runs"));
    add(Text("--out", "FILE", "write the results document (JSON)"));
    add(Number("--effort", "MU", "bound on the gain norm ||K|| at the nodes", 0.0, 1e12, true));
    add(Number("--damping", "Z", "pole region: damping ratio >= Z at the nodes", 0.0, 0.999999));
    add(Number("--max-frequency", "W", "pole region: |lambda| <= W at the nodes [rad/s]", 0.0, 1e12, true));
    add(Flag("--l2", "minimise the induced L2 gain w -> z (z = C x + D w + Du u) instead of a stability margin"));
    add(Text("--table-out", "T.json", "write the tabulated gain table (lpv-gain-table/1)"));
    add(Integer("--subdivisions", "S", "split each node interval of the output table into S", 1, 1000));
    add(Integer("--samples", "Q", "LMI samples per cell and axis", 1, 1000));
    add(Flag("--no-falsify", "skip the falsifier's search on the given and the refined tables"));
    add(Text("--integrator", "NAME", "integrator of the sampled-data loop", {"rk4", "cvode"}));
    add(Number("--dt", "DT", "control sample period [s]", 0.0, kInf, true));
    add(Number("--duration", "T", "final time [s]", 0.0, kInf, true));
    add(Number("--rtol", "R", "CVODE relative tolerance", 0.0, 1.0, true));
    add(Number("--atol", "A", "CVODE absolute tolerance [units of x]", 0.0, kInf, true));
    return c;
  }();
  return catalogue;
}

CommandOption Opt(std::string name, std::string default_text = "", std::string help = "") {
  return CommandOption{std::move(name), std::move(help), std::move(default_text)};
}

// The options of `certify` shared by `search` (lpv/cli/certify_support.h).
std::vector<CommandOption> CertifyFamily() {
  const CertifyOptions certify;
  return {Opt("--lyapunov", "constant"),
          Opt("--decay", N(certify.decay_rate)),
          Opt("--condition-bound", N(certify.condition_bound)),
          Opt("--solver", "ipopt"),
          Opt("--max-cells", N(static_cast<double>(certify.whole_set.max_cells))),
          Opt("--polya", N(certify.polya_order)),
          Opt("--whole-set", "refinement"),
          Opt("--rate-term", "auto"),
          Opt("--max-scalars", N(static_cast<double>(certify.max_lmi_scalars))),
          Opt("--no-nested")};
}

std::vector<CommandSpec> MakeCommands() {
  std::vector<CommandSpec> commands;
  const std::string lesson_rate = N(lesson::kScheduleRateLimit);
  {
    CommandSpec c{"validate", {"FILE [--json]"},
                  "Load an lpv-problem/1 file (or a gain table, campaign or nonlinear plant, recognised by its "
                  "\"format\" key) with every check of its format and print what it holds.",
                  {Opt("--json")}};
    commands.push_back(c);
  }
  {
    const TrimOptions t;
    CommandSpec c{"trim", {"PLANT.json [--trim-tol T] [--out MODEL.json] [--json]"},
                  "Trim an lpv-plant/1 file at every node of its parameters' grid: f(x, u, rho) = 0 with the file's "
                  "trim conditions and bounds, solved by Ipopt with exact derivatives, continued across the grid "
                  "from the node nearest the nominal point. A node that does not converge has no trim.",
                  {Opt("--trim-tol", N(t.tolerance)),
                   Opt("--out", "", "write the linearisation at the trims as a gridded lpv-problem/1 model with "
                                    "the trims (only when every node has one, else exit status 3)"),
                   Opt("--json")}};
    commands.push_back(c);
  }
  {
    const QuadraticStabilityOptions q;
    CommandSpec c{"export-sdpa", {"FILE OUT [--decay A] [--condition-bound K] [--json]"},
                  "Write the quadratic-stability LMI of the file's A (a constant P at the vertices, box corners "
                  "or grid points) to OUT in SDPA sparse format (.dat-s).",
                  {Opt("--decay", N(q.decay_rate)), Opt("--condition-bound", N(q.condition_bound)), Opt("--json")}};
    commands.push_back(c);
  }
  {
    CommandSpec c{"certify",
                  {"FILE [--table T.json] [options]",
                   "PLANT [--nodes LIST | --table T.json] [--rate NU] [--no-search] [options]"},
                  "Stability of dx/dt = A(rho) x over the whole parameter set at the file's rate bounds, with a "
                  "verified Lyapunov certificate of the class given (poorer classes nested unless --no-nested); "
                  "with --table, of the interpolated closed loop A - Bu K, with its loop margins. PLANT, a "
                  "registered plant ('lesson'): its gain table's loop, with the largest certified rate per class.",
                  CertifyFamily()};
    for (CommandOption o : {Opt("--table", "", "an lpv-gain-table/1 file: certify A - Bu K with K interpolated "
                                               "as the runtime does (with PLANT: the plant's loop with this "
                                               "table)"),
                            Opt("--evidence"), Opt("--nodes", "0,0.5,1", "(PLANT) the design nodes (lesson's default)"),
                            Opt("--rate", lesson_rate, "(PLANT) the schedule's rate bound [1/s] (lesson's default)"),
                            Opt("--no-search", "", "(PLANT) certify at --rate only"), Opt("--quiet"),
                            Opt("--json")}) {
      c.options.push_back(o);
    }
    commands.push_back(c);
  }
  {
    const SearchOptions s;
    CommandSpec c{"search", {"FILE --over rate|rate:NAME|range:NAME|decay [--tol T] [--table T.json] [options]"},
                  "The largest rate bound, range scaling or decay rate that certify proves, as a bracket "
                  "[certified, not certified] found by bisection.",
                  {Opt("--over", "(required)"), Opt("--tol", N(s.tolerance)),
                   Opt("--max-evaluations", N(s.max_evaluations)), Opt("--no-warm-start")}};
    for (const CommandOption& o : CertifyFamily()) c.options.push_back(o);
    for (CommandOption o : {Opt("--table"), Opt("--quiet"), Opt("--json")}) c.options.push_back(o);
    commands.push_back(c);
  }
  {
    const L2GainOptions g;
    CommandSpec c{"gain", {"FILE [--table T.json] [options]"},
                  "A certified upper bound on the induced L2 gain w -> z over the set at the file's rate bounds; "
                  "with --table, of the closed loop (A - Bu K, B, C - Du K, D).",
                  {Opt("--lyapunov", "constant"), Opt("--polya", N(g.polya_order)), Opt("--solver", "ipopt"),
                   Opt("--max-cells", N(static_cast<double>(WholeSetCheckOptions{}.max_cells))), Opt("--table"),
                   Opt("--refinement-steps", N(g.refinement_tighten_steps)), Opt("--quiet"), Opt("--json")}};
    commands.push_back(c);
  }
  {
    CommandSpec c{"verify", {"DIR [--json]"},
                  "Re-verify an evidence package without solving: checksums, and the certificate (a feasible "
                  "verdict's P, an infeasible verdict's Z). Exit status 0 checks out, 3 does not, 2 unreadable.",
                  {Opt("--json")}};
    commands.push_back(c);
  }
  {
    const FalsifyOptions f;
    CommandSpec c{"falsify", {"FILE|PLANT [--table T.json] [--rate NU] [--horizon T] [options]"},
                  "Search admissible schedules (periodic, at the rate bounds) for one along which "
                  "dx/dt = A(rho(t)) x grows; the Floquet growth rate of the winner is confirmed with CVODE. "
                  "Nonlinear loops: registered plants ('lesson') and lpv-nonlinear/1 files.",
                  {Opt("--table", "", "an lpv-gain-table/1 file (problem files and registered plants)"),
                   Opt("--rate", "the file's rate bounds", "one rate bound for every parameter [1/s]"),
                   Opt("--horizon", "chosen from the growth rate"), Opt("--waypoints", N(f.max_waypoints)),
                   Opt("--starts", N(f.random_starts)), Opt("--seed", N(static_cast<double>(f.seed))),
                   Opt("--csv", "", "write the winning schedule and the state trajectory"),
                   Opt("--amplitudes", "", "(nonlinear loops) initial-state amplitudes, comma-separated"),
                   Opt("--refine", "0", "(nonlinear loops) CVODE simulations to optimise the schedule"),
                   Opt("--quiet"), Opt("--json")}};
    commands.push_back(c);
  }
  {
    const RateBracketOptions r;
    CommandSpec c{"rates", {"FILE|PLANT [--table T.json] [--classes 'C1;C2;...'] [--tol T] [options]"},
                  "Per Lyapunov class, the largest certified rate bound and the smallest rate bound at which a "
                  "destabilising schedule is found; a certified rate at or above a falsified one is flagged.",
                  {Opt("--table"), Opt("--classes", "constant;affine;poly:2"), Opt("--nodes", "0,0.5,1", "(PLANT) the design nodes (lesson's default)"),
                   Opt("--tol", N(r.search.tolerance)), Opt("--solver", "ipopt"),
                   Opt("--csv", "", "write both searches' history"), Opt("--quiet"), Opt("--json")}};
    commands.push_back(c);
  }
  {
    CommandSpec c{"campaign", {"FILE [--threads N] [--shard i/N] [--out RESULTS.json] [--csv FILE] [--quiet] [--json]",
                               "merge RESULTS.json... [--out FILE] [--csv FILE] [--json]"},
                  "Run an lpv-campaign/1 verification campaign (transition tests, Monte Carlo, faults) with its "
                  "pass/fail criteria, in threads or shards; 'merge' joins shards' results.",
                  {Opt("--threads", "the hardware threads"), Opt("--shard", "1/1"), Opt("--out"),
                   Opt("--csv", "", "write one row per run"), Opt("--quiet"), Opt("--json")}};
    commands.push_back(c);
  }
  {
    const SynthesisOptions s;
    CommandSpec c{"synthesize",
                  {"FILE [--lyapunov C] [--decay A] [--l2] [--table-out T.json] [options]",
                   "PLANT [--nodes LIST] [--rate NU] [options]"},
                  "State feedback u = -K(rho) x by LMIs, tabulated at the nodes (or vertices), and the tabulated "
                  "loop certified as the runtime interpolates it. PLANT, a registered plant ('lesson'): end to "
                  "end on its linearisation, simulated beside the plant's own table (CVODE).",
                  {Opt("--lyapunov", "constant"), Opt("--decay", "0 (PLANT: 1)"), Opt("--effort", N(s.effort_bound)),
                   Opt("--damping", "none"), Opt("--max-frequency", "none"), Opt("--l2"),
                   Opt("--polya", N(s.polya_order), "(polytopes) Polya order of the vertex conditions"),
                   Opt("--table-out"), Opt("--evidence"), Opt("--solver", "ipopt"),
                   Opt("--nodes", "0,0.5,1", "(PLANT) the design nodes (lesson's default)"),
                   Opt("--rate", lesson_rate, "(PLANT) the schedule's rate bound [1/s] (lesson's default)"), Opt("--json")}};
    commands.push_back(c);
  }
  {
    const InterpolationOptions i;
    CommandSpec c{"interpolate", {"FILE --table T.json [--lyapunov C] [--table-out OUT.json] [options]"},
                  "Stability-preserving interpolation of a gain table (nodal Y, K = W Y^-1 on refined nodes), "
                  "compared with plain linear interpolation of K: certificates, frozen stability, falsification. "
                  "OUT is written only when certified (else exit status 3).",
                  {Opt("--table", "(required)", "the lpv-gain-table/1 file whose gains are interpolated"),
                   Opt("--lyapunov", "constant"), Opt("--decay", "0"), Opt("--subdivisions", N(i.table_subdivisions)),
                   Opt("--samples", N(i.cell_samples)), Opt("--no-falsify"), Opt("--table-out"),
                   Opt("--solver", "ipopt"), Opt("--quiet"), Opt("--json")}};
    commands.push_back(c);
  }
  {
    const CvodeOptions cvode;
    CommandSpec c{"simulate", {"PLANT [--nodes LIST | --table T.json] [--integrator rk4|cvode] [--dt DT] [options]"},
                  "A registered plant's scenario ('lesson': the lesson's scheduled second-order axis) as a "
                  "sampled-data loop through the library's runtime (conditioner, gain table, scheduled "
                  "controller), with metrics and an optional CSV trace.",
                  {Opt("--nodes", "0,0.5,1", "the design nodes"),
                   Opt("--table", "", "simulate with this lpv-gain-table/1 table instead of the node design"),
                   Opt("--integrator", "rk4"), Opt("--dt", N(lesson::kDefaultDt), "control sample period [s] (lesson's default)"),
                   Opt("--duration", N(lesson::kDefaultDuration), "final time [s] (lesson's default)"), Opt("--rtol", N(cvode.rtol), "(cvode) relative tolerance"),
                   Opt("--atol", N(cvode.atol), "(cvode) absolute tolerance"),
                   Opt("--csv", "", "write the trace with the plant's columns"), Opt("--json")}};
    commands.push_back(c);
  }
  for (const CommandSpec& c : commands) {
    for (const CommandOption& o : c.options) Option(o.name);  // every entry is in the catalogue
  }
  return commands;
}

void Wrap(std::ostringstream& out, const std::string& text, std::size_t indent, std::size_t width = 100) {
  std::istringstream words(text);
  std::string word;
  std::size_t column = indent;
  out << std::string(indent, ' ');
  bool first = true;
  while (words >> word) {
    if (!first && column + 1 + word.size() > width) {
      out << "\n" << std::string(indent, ' ');
      column = indent;
      first = true;
    }
    if (!first) {
      out << ' ';
      ++column;
    }
    out << word;
    column += word.size();
    first = false;
  }
  out << "\n";
}

}  // namespace

bool CommandSpec::Accepts(const std::string& option) const {
  for (const CommandOption& o : options) {
    if (o.name == option) return true;
  }
  return false;
}

const CommandOption& CommandSpec::Entry(const std::string& option) const {
  for (const CommandOption& o : options) {
    if (o.name == option) return o;
  }
  throw std::logic_error("lpv " + name + " has no option " + option);
}

const std::vector<CommandSpec>& Commands() {
  static const std::vector<CommandSpec> commands = MakeCommands();
  return commands;
}

const CommandSpec* FindCommand(const std::string& name) {
  for (const CommandSpec& c : Commands()) {
    if (c.name == name) return &c;
  }
  return nullptr;
}

const CommandSpec& Command(const std::string& name) {
  const CommandSpec* c = FindCommand(name);
  if (c == nullptr) throw std::logic_error("no command definition for '" + name + "'");
  return *c;
}

const OptionSpec& Option(const std::string& name) {
  const auto it = Catalogue().find(name);
  if (it == Catalogue().end()) throw std::logic_error("no option definition for '" + name + "'");
  return it->second;
}

std::string RangeText(const OptionSpec& o) {
  switch (o.kind) {
    case Kind::kFlag:
      return "";
    case Kind::kText: {
      std::string text;
      for (const std::string& c : o.choices) text += (text.empty() ? "" : "|") + c;
      return text;
    }
    case Kind::kInteger:
      return std::to_string(static_cast<long long>(o.min)) + ".." + std::to_string(static_cast<long long>(o.max));
    case Kind::kNumber:
      return std::string(o.min_open ? "(" : "[") + N(o.min) + ", " + (std::isfinite(o.max) ? N(o.max) + "]" : "inf)");
  }
  return "";
}

std::string UsageText(const CommandSpec& command) {
  std::string text;
  for (std::size_t i = 0; i < command.forms.size(); ++i) {
    text += (i == 0 ? "usage: lpv " : "\n       lpv ") + command.name + " " + command.forms[i];
  }
  return text + "\n       (lpv " + command.name + " --help for every option)";
}

std::string HelpText(const CommandSpec& command) {
  std::ostringstream out;
  for (std::size_t i = 0; i < command.forms.size(); ++i) {
    out << (i == 0 ? "usage: lpv " : "       lpv ") << command.name << " " << command.forms[i] << "\n";
  }
  out << "\n";
  Wrap(out, command.summary, 0);
  out << "\noptions:\n";
  for (const CommandOption& entry : command.options) {
    const OptionSpec& o = Option(entry.name);
    std::string head = "  " + o.name + (o.value_name.empty() ? "" : " " + o.value_name);
    std::string help = entry.help.empty() ? o.help : entry.help;
    const std::string range = RangeText(o);
    if (!range.empty()) help += (o.kind == Kind::kText ? "; one of " : "; in ") + range;
    if (!entry.default_text.empty()) help += "; default " + entry.default_text;
    out << head << "\n";
    Wrap(out, help, 6);
  }
  out << "  --help\n      this help\n";
  return out.str();
}

std::string GlobalHelpText() {
  std::ostringstream out;
  out << "usage: lpv COMMAND [ARGS...]     (lpv COMMAND --help: the command's options)\n"
         "commands:\n";
  for (const CommandSpec& c : Commands()) {
    for (const std::string& form : c.forms) out << "  " << c.name << " " << form << "\n";
    Wrap(out, c.summary, 6);
  }
  out << "  --version, --help\n"
         "exit status: 0 ran (whatever the verdict), 2 bad usage or input, 3 a package that does not\n"
         "check out (verify) or an output that could not be written for want of a certificate\n"
         "(interpolate) or of trims (trim --out), 1 internal failure; progress goes to stderr (--quiet\n"
         "silences it), reports to stdout\n";
  return out.str();
}

std::string MarkdownReference() {
  std::ostringstream out;
  for (const CommandSpec& c : Commands()) {
    out << "### `lpv " << c.name << "`\n\n```\n";
    for (const std::string& form : c.forms) out << "lpv " << c.name << " " << form << "\n";
    out << "```\n\n" << c.summary << "\n\n| option | meaning | accepted | default |\n|---|---|---|---|\n";
    for (const CommandOption& entry : c.options) {
      const OptionSpec& o = Option(entry.name);
      std::string help = entry.help.empty() ? o.help : entry.help;
      std::string range = RangeText(o);
      for (std::string* cell : {&help, &range}) {
        for (std::size_t p = cell->find('|'); p != std::string::npos; p = cell->find('|', p + 2)) cell->replace(p, 1, "\\|");
      }
      out << "| `" << o.name << (o.value_name.empty() ? "" : " " + o.value_name) << "` | " << help << " | "
          << (range.empty() ? "" : "`" + range + "`") << " | " << entry.default_text << " |\n";
    }
    out << "\n";
  }
  return out.str();
}

}  // namespace lpv::cli
