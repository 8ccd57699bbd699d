#include "examples/lesson/lesson_design.h"

#include <cmath>
#include <utility>

#include "lpv/core/error.h"
#include "examples/lesson/lesson_axis.h"

namespace lpv::lesson {

double LessonNaturalFrequency(double rho) { return 2.2 - 0.4 * rho; }

LessonNodeGains DesignLessonNode(double rho) {
  const PlantCoefficients c = LessonPlantCoefficients(rho);
  const double zeta = kDesignDamping;
  const double wn = LessonNaturalFrequency(rho);
  return {rho, (wn * wn - c.b) / c.g, (2.0 * zeta * wn - c.a) / c.g, wn * wn / c.g};
}

void ValidateLessonNodes(const std::vector<double>& nodes, const std::string& source) {
  if (nodes.size() < 2) {
    ThrowInputError(source, "nodes", "needs at least two nodes", std::to_string(nodes.size()));
  }
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const std::string field = "nodes[" + std::to_string(i) + "]";
    const double rho = nodes[i];
    if (!std::isfinite(rho)) ThrowInputError(source, field, "must be finite", FormatNumber(rho));
    if (rho < kEnvelopeMin || rho > kEnvelopeMax) {
      ThrowInputError(source, field, "must lie in the envelope [0, 1]", FormatNumber(rho));
    }
    if (i > 0 && !(rho > nodes[i - 1])) {
      ThrowInputError(
          source, field,
          "nodes must be strictly increasing (previous " + FormatNumber(nodes[i - 1]) + ")",
          FormatNumber(rho));
    }
  }
}

std::vector<LessonNodeGains> DesignLessonNodes(const std::vector<double>& nodes) {
  ValidateLessonNodes(nodes);
  std::vector<LessonNodeGains> gains;
  gains.reserve(nodes.size());
  for (double rho : nodes) gains.push_back(DesignLessonNode(rho));
  return gains;
}

GainTable MakeLessonGainTable(const std::vector<double>& nodes) {
  const std::vector<LessonNodeGains> gains = DesignLessonNodes(nodes);
  std::vector<GainNode> table_nodes;
  table_nodes.reserve(gains.size());
  for (const LessonNodeGains& g : gains) {
    GainNode node;
    node.K.resize(1, 2);
    node.K << g.k1, g.k2;
    node.Kr.resize(1, 1);
    node.Kr << g.kr;
    node.x_trim = Eigen::VectorXd::Zero(2);
    node.u_trim = Eigen::VectorXd::Zero(1);
    table_nodes.push_back(std::move(node));
  }
  RectilinearGrid grid({GridAxis{"rho", "1", nodes}}, "lesson nodes");
  return GainTable("lesson", 1, std::move(grid),
                   SignalList({{"position", ""}, {"rate", ""}}, "lesson states"),
                   SignalList({{"u", ""}}, "lesson inputs"),
                   SignalList({{"r", ""}}, "lesson references"), std::move(table_nodes));
}

std::vector<double> DefaultLessonNodes() { return {0.0, 0.5, 1.0}; }

}  // namespace lpv::lesson
