#include "lpv/plant/plant_workflows.h"

#include <utility>

#include "lpv/analysis/closed_loop.h"
#include "lpv/core/error.h"
#include "lpv/falsify/schedule.h"

namespace lpv {

std::vector<double> PlantTableNodes(const RegisteredPlant& plant, const GainTable& table, const std::string& source) {
  plant.check_table(table, source);
  if (table.grid().dims() != 1) ThrowInputError(source, "grid", "the plant's table has one parameter");
  std::vector<double> nodes = table.grid().axis(0).points;
  plant.validate_nodes(nodes, source);
  return nodes;
}

MatrixFunctionPtr PlantClosedLoop(const RegisteredPlant& plant, const GainTable& table) {
  return ClosedLoopFunction(plant.state_matrix, plant.input_matrix, GainFunction(table));
}

TableLoopCertificationReport CertifyPlantTable(const RegisteredPlant& plant, const GainTable& table, double rate,
                                               LmiSolver& solver, const TableLoopCertificationOptions& options) {
  const ParameterSet parameters = plant.parameters(rate, table.grid().axis(0).points);
  return CertifyTableLoop(plant.state_matrix, plant.input_matrix, table, parameters, solver, options);
}

RateBracketReport PlantRateBrackets(const RegisteredPlant& plant, const GainTable& table, double rate,
                                    LmiSolver& solver, const RateBracketOptions& options) {
  const MatrixFunctionPtr closed = PlantClosedLoop(plant, table);
  return RateBrackets(*closed, plant.parameters(rate, table.grid().axis(0).points), solver, options);
}

NonlinearFalsifyReport FalsifyPlant(const RegisteredPlant& plant, std::shared_ptr<const GainTable> table,
                                    const NonlinearFalsifyOptions& options) {
  const NonlinearLoop loop = plant.nonlinear_loop(std::move(table));
  const double rate = options.search.rate;
  const ScheduleSpace space = ScheduleSpace::FromParameters(plant.parameters(rate, plant.default_nodes), rate);
  return FalsifyNonlinear(loop, space, options);
}

}  // namespace lpv
