// Checks that a gain table and an LPV model are expressed in the same
// coordinates (§2: a smooth table over incompatible coordinates is
// meaningless) and that the table's grid lies inside the model's envelope.
// Lives in lpv/schedule so that lpv/model does not depend on gain tables.
#ifndef LPV_SCHEDULE_TABLE_MODEL_CHECK_H_
#define LPV_SCHEDULE_TABLE_MODEL_CHECK_H_

#include <string>

#include "lpv/model/lpv_model.h"
#include "lpv/schedule/gain_table.h"

namespace lpv {

/// Description of a table for messages: "gain table 'NAME' vVERSION".
std::string GainTableSource(const GainTable& table);

/// Throws InputError (source "gain table 'NAME' vN vs MODEL_SOURCE") unless
///  - the model is scheduled by parameters (not a polytope: field "scheduling");
///  - the table's grid axes are the model's parameters, same names, units and
///    order (field "grid axes[i]"), and every breakpoint lies inside the
///    parameter's [min, max] (field "grid.axes[i].points[k]");
///  - the table's states equal the model's states (field "states[i]") and the
///    table's inputs equal the model's control inputs (columns of Bu; field
///    "inputs[i]"), in names, units and order.
/// The message names the first mismatch and both values.
void CheckTableMatchesModel(const GainTable& table, const LpvModel& model,
                            const std::string& model_source);

}  // namespace lpv

#endif  // LPV_SCHEDULE_TABLE_MODEL_CHECK_H_
