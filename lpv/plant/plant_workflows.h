// The workflows over a registered plant (registered_plant.h) and one of its
// gain tables: the table's loop certified with its rate search, rate
// brackets (certified vs falsified), falsification of the nonlinear loop.
// Each takes the plant, not its name; the `lpv` commands look the plant up
// and print the reports. Synthesis is plant_synthesis.h.
#ifndef LPV_PLANT_PLANT_WORKFLOWS_H_
#define LPV_PLANT_PLANT_WORKFLOWS_H_

#include <memory>
#include <string>
#include <vector>

#include "lpv/analysis/matrix_function.h"
#include "lpv/analysis/table_loop_certification.h"
#include "lpv/falsify/nonlinear_falsifier.h"
#include "lpv/falsify/rate_brackets.h"
#include "lpv/lmi/lmi_solver.h"
#include "lpv/plant/registered_plant.h"
#include "lpv/schedule/gain_table.h"

namespace lpv {

/// The design nodes of `table`'s single axis, after plant.check_table
/// (throws InputError naming `source`).
std::vector<double> PlantTableNodes(const RegisteredPlant& plant, const GainTable& table, const std::string& source);

/// The interpolated closed loop A(rho) - Bu(rho) K(rho) of `table` on the
/// plant's linearisation (K multilinear over the nodes, as the runtime
/// evaluates it).
MatrixFunctionPtr PlantClosedLoop(const RegisteredPlant& plant, const GainTable& table);

/// CertifyTableLoop of `table` on the plant at |rho'| <= rate.
TableLoopCertificationReport CertifyPlantTable(const RegisteredPlant& plant, const GainTable& table, double rate,
                                               LmiSolver& solver, const TableLoopCertificationOptions& options);

/// RateBrackets of `table`'s closed loop; `rate` is the rate bound of the
/// parameters handed to the searches (their starting point).
RateBracketReport PlantRateBrackets(const RegisteredPlant& plant, const GainTable& table, double rate,
                                    LmiSolver& solver, const RateBracketOptions& options);

/// FalsifyNonlinear of the plant's nonlinear loop with `table`'s feedback,
/// schedules inside the envelope within |rho'| <= options.search.rate.
NonlinearFalsifyReport FalsifyPlant(const RegisteredPlant& plant, std::shared_ptr<const GainTable> table,
                                    const NonlinearFalsifyOptions& options);

}  // namespace lpv

#endif  // LPV_PLANT_PLANT_WORKFLOWS_H_
