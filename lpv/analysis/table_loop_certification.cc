#include "lpv/analysis/table_loop_certification.h"

#include <cmath>
#include <iomanip>
#include <sstream>

#include "lpv/analysis/closed_loop.h"
#include "lpv/core/text_table.h"

namespace lpv {

namespace {

std::string Num(double x, int precision = 4) {
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  std::ostringstream s;
  s << std::setprecision(precision) << x;
  return s.str();
}

std::string LargestRate(const TableLoopClassResult& r) {
  std::ostringstream largest;
  if (r.searched && r.search.rate_independent) {
    largest << (r.search.has_certified ? "any rate (a constant P has no rate term)" : "none, at any rate");
  } else if (r.searched) {
    largest << (r.search.has_certified ? Num(r.search.certified, 5) : std::string("none")) << " (bracket ["
            << (r.search.has_certified ? Num(r.search.certified, 5) : std::string("none")) << ", "
            << (r.search.has_not_certified ? Num(r.search.not_certified, 5) : std::string("not reached")) << "], "
            << r.search.evaluations << " certifications, " << r.search.solves << " LMI solves)";
  } else {
    largest << "not searched";
  }
  return largest.str();
}

}  // namespace

TableLoopCertificationReport CertifyTableLoop(const MatrixFunctionPtr& A, const MatrixFunctionPtr& Bu,
                                              const GainTable& table, const ParameterSet& parameters,
                                              LmiSolver& solver, const TableLoopCertificationOptions& options) {
  std::vector<LyapunovClass> classes = options.classes;
  if (classes.empty()) {
    for (const char* c : {"constant", "affine", "poly:2"}) classes.push_back(LyapunovClass::Parse(c));
  }
  const MatrixFunctionPtr K = GainFunction(table);
  const MatrixFunctionPtr closed = ClosedLoopFunction(A, Bu, K);
  TableLoopCertificationReport report;
  for (const LyapunovClass& c : classes) {
    TableLoopClassResult r;
    CertifyOptions certify = options.certify;
    certify.lyapunov = c;
    r.report = Certify(*closed, parameters, solver, certify);
    if (options.search_rates) {
      SearchOptions s;
      s.certify = certify;
      r.search = Search(*closed, parameters, solver, SearchTarget::Parse("rate"), s);
      r.searched = true;
    }
    report.classes.push_back(std::move(r));
  }
  std::vector<std::vector<double>> nodes;
  for (std::size_t i = 0; i < table.grid().dims(); ++i) nodes.push_back(table.grid().axis(i).points);
  report.margins = AnalyseTableMargins(*A, *Bu, *K, nodes, parameters.Names(), options.certify.frozen);
  return report;
}

std::string TableLoopCertificationReport::FullReport(const std::string& rate_label) const {
  std::ostringstream out;
  if (classes.empty()) return "";
  const CertifyReport& first = classes.front().report;
  out << "  frozen: " << (first.frozen.stable ? "stable" : "UNSTABLE") << " at " << first.frozen.points
      << " points; worst abscissa " << Num(first.frozen.worst_abscissa.spectral_abscissa) << " 1/s at "
      << first.frozen.worst_abscissa.label << ", worst damping " << Num(first.frozen.worst_damping.min_damping)
      << " at " << first.frozen.worst_damping.label << "\n";
  for (std::size_t i = 0; i < first.frozen.nodes.size(); ++i) {
    const FrozenPointReport& p = first.frozen.nodes[i];
    out << "    node " << p.label << ": damping " << Num(p.min_damping) << ", natural frequency "
        << Num(p.modes.front().natural_frequency) << " rad/s";
    if (i < margins.nodes.size()) {
      const std::vector<LoopMargins>& channels = margins.nodes[i].margins;
      for (std::size_t k = 0; k < channels.size(); ++k) {
        out << "; " << (channels.size() > 1 ? "input " + std::to_string(k) + ": " : "") << ChannelMarginText(channels[k]);
      }
    }
    out << "\n";
  }
  out << "  " << TableMarginLine(margins) << "\n";
  TextTable by_class({"Lyapunov class", rate_label, "guarantee", "largest certified rate"},
                     std::vector<TextTable::Align>(4, TextTable::Align::kLeft));
  for (const TableLoopClassResult& r : classes) {
    std::ostringstream verdict;
    verdict << VerdictName(r.report.verdict);
    if (r.report.verdict == Verdict::kFeasible) verdict << ", margin " << Num(r.report.margin, 3);
    by_class.AddRow({r.report.lyapunov.ToString(), verdict.str(), CertificateGuaranteeName(r.report.guarantee),
                     LargestRate(r)});
  }
  by_class.Print(out, "  ", " | ");
  return out.str();
}

}  // namespace lpv
