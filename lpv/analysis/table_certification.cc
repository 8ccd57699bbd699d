#include "lpv/analysis/table_certification.h"

#include <cmath>
#include <cstdio>

#include <algorithm>
#include <limits>
#include <stdexcept>

#include "lpv/analysis/frozen_analysis.h"
#include "lpv/analysis/lyapunov_lmi.h"

namespace lpv {

TableMarginReport AnalyseTableMargins(const MatrixFunction& A, const MatrixFunction& Bu,
                                      const MatrixFunction& K,
                                      const std::vector<std::vector<double>>& nodes,
                                      const std::vector<std::string>& names,
                                      const FrozenAnalysisOptions& options,
                                      const LoopMarginOptions& sweep) {
  if (A.dims() != nodes.size() || Bu.dims() != nodes.size() || K.dims() != nodes.size()) {
    throw std::invalid_argument("AnalyseTableMargins: functions and node axes disagree on the parameters");
  }
  const double inf = std::numeric_limits<double>::infinity();
  TableMarginReport report;
  report.min_gain_margin = inf;
  report.min_upper_gain_margin = inf;
  report.min_phase_margin_deg = inf;
  report.min_disk_margin = inf;
  auto at = [&](const Eigen::VectorXd& rho) {
    MarginPoint p;
    p.rho = rho;
    p.label = PointLabel(names, rho);
    p.margins = InputLoopMargins(A.Evaluate(rho), Bu.Evaluate(rho), K.Evaluate(rho), sweep);
    return p;
  };
  // Keeps the first point where a figure is smallest.
  auto keep_smallest = [](double value, const MarginPoint& p, double* best, MarginPoint* where) {
    if (value < *best || where->label.empty()) {
      if (value <= *best) {
        *best = value;
        *where = p;
      }
    }
  };
  for (const Eigen::VectorXd& rho : DenseFrozenPoints(nodes, options)) {
    MarginPoint p = at(rho);
    ++report.points;
    bool unstable = false;
    for (const LoopMargins& m : p.margins) {
      unstable = unstable || !m.closed_loop_stable;
      keep_smallest(m.gain_margin, p, &report.min_gain_margin, &report.worst_gain);
      keep_smallest(m.phase_margin_deg, p, &report.min_phase_margin_deg, &report.worst_phase);
      keep_smallest(m.disk_margin, p, &report.min_disk_margin, &report.worst_disk);
      report.max_lower_gain_margin = std::max(report.max_lower_gain_margin, m.lower_gain_margin);
      report.min_upper_gain_margin = std::min(report.min_upper_gain_margin, m.upper_gain_margin);
    }
    if (unstable) ++report.unstable_points;
  }
  FrozenAnalysisOptions just_nodes = options;
  just_nodes.subdivisions = 1;
  just_nodes.max_points = std::numeric_limits<long>::max();
  for (const Eigen::VectorXd& rho : DenseFrozenPoints(nodes, just_nodes)) report.nodes.push_back(at(rho));
  return report;
}

namespace {

std::string Fixed(double x, int digits = 4) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.*g", digits, x);
  return buffer;
}

}  // namespace

std::string ChannelMarginText(const LoopMargins& m) {
  if (!m.closed_loop_stable) return "closed loop unstable (no margins)";
  auto db = [](double x) { return std::isfinite(x) ? Fixed(x) + " dB" : std::string(x > 0 ? "inf dB" : "-inf dB"); };
  return "gain [" + Fixed(m.lower_gain_margin) + ", " + Fixed(m.upper_gain_margin) + "] (" + db(m.lower_gain_margin_db) +
         ", " + db(m.upper_gain_margin_db) + "), phase " + Fixed(m.phase_margin_deg) + " deg, disk " +
         Fixed(m.disk_margin) + " (gain [" + Fixed(m.disk_lower_gain) + ", " + Fixed(m.disk_upper_gain) +
         "], phase +-" + Fixed(m.disk_phase_margin_deg) + " deg)";
}

std::string TableMarginLine(const TableMarginReport& r) {
  std::string line = "loop at input (" + std::to_string(r.points) + " frozen points): ";
  if (r.unstable_points > 0) line += std::to_string(r.unstable_points) + " with an UNSTABLE frozen loop (no margins); ";
  auto db = [](double x) { return x > 0.0 && std::isfinite(x) ? Fixed(20.0 * std::log10(x)) + " dB" : std::string(x > 0 ? "inf dB" : "-inf dB"); };
  line += "every loop tolerates gain factors in [" + Fixed(r.max_lower_gain_margin) + ", " +
          Fixed(r.min_upper_gain_margin) + "] (" + db(r.max_lower_gain_margin) + ", " + db(r.min_upper_gain_margin) +
          "); smallest gain margin " + Fixed(r.min_gain_margin) +
          (r.worst_gain.label.empty() ? "" : " at " + r.worst_gain.label) + ", smallest phase margin " +
          Fixed(r.min_phase_margin_deg) + " deg" + (r.worst_phase.label.empty() ? "" : " at " + r.worst_phase.label) +
          ", smallest disk margin " + Fixed(r.min_disk_margin) +
          (r.worst_disk.label.empty() ? "" : " at " + r.worst_disk.label);
  return line;
}

}  // namespace lpv
