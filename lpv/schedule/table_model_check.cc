#include "lpv/schedule/table_model_check.h"

#include "lpv/core/error.h"
#include "lpv/model/compatibility.h"
#include "lpv/model/signal.h"

namespace lpv {

std::string GainTableSource(const GainTable& table) {
  return "gain table '" + table.name() + "' v" + std::to_string(table.version());
}

void CheckTableMatchesModel(const GainTable& table, const LpvModel& model,
                            const std::string& model_source) {
  const std::string table_source = GainTableSource(table);
  if (model.scheduling() != LpvModel::Scheduling::kParameters) {
    ThrowInputError(table_source + " vs " + model_source, "scheduling",
                    "a gain table is scheduled on parameters; the model is polytopic",
                    std::to_string(model.n_vertices()) + " vertices");
  }
  CheckGridWithinParameters(table.grid(), table_source, model.parameters(), model_source);
  CheckCompatible(table.states(), table_source, model.states(), model_source, "states");
  CheckCompatible(table.inputs(), table_source, model.inputs(), model_source, "inputs");
}

}  // namespace lpv
