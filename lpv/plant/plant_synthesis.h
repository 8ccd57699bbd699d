// Synthesis on a registered plant, end to end (§4, §10): a state-feedback
// table u = -K(rho) x + Kr(rho) r synthesised by LMIs on the plant's
// linearisation over its envelope at |rho'| <= rate (lpv::Synthesize, Kr
// for unit DC gain to plant.tracked_output at every node); the synthesised
// table certified as the runtime interpolates it (inside Synthesize), the
// plant's own design table certified the same way (same class, rate and
// decay), and both run through the plant's sampled-data simulation. The
// report prints itself (FullReport), as `lpv synthesize lesson` shows it.
#ifndef LPV_PLANT_PLANT_SYNTHESIS_H_
#define LPV_PLANT_PLANT_SYNTHESIS_H_

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "lpv/analysis/certify.h"
#include "lpv/lmi/lmi_solver.h"
#include "lpv/plant/registered_plant.h"
#include "lpv/schedule/gain_table.h"
#include "lpv/sim/integrator.h"
#include "lpv/synthesis/synthesis.h"

namespace lpv {

/// One table of the comparison: its certificate and its simulated run.
struct PlantTableRun {
  std::string name;  ///< "synthesised table" or the plant's design_name
  std::shared_ptr<const GainTable> table;
  CertifyReport certificate;
  SimulationResult simulation;  ///< the plant's default run (no trace)
};

/// The outcome of SynthesizePlantTable.
struct PlantSynthesisReport {
  SynthesisReport synthesis;
  /// The synthesised table's run (when the synthesis produced one), then the
  /// plant's design table's.
  std::vector<PlantTableRun> runs;
  std::string plant_name;   ///< the registered name
  double rate = 0.0;        ///< [1/s]
  double decay_rate = 0.0;  ///< imposed [1/s]
  LyapunovClass lyapunov;   ///< of Y and W

  /// The synthesised run, or nullptr.
  const PlantTableRun* synthesized() const;
  /// The design table's run.
  const PlantTableRun& design() const { return runs.back(); }
  /// A header line with the synthesis summary, then per table a line with
  /// verdict, guarantee, certified decay and the run's metrics, and its
  /// node gains; every line ends in a newline.
  std::string FullReport() const;
};

/// Synthesises over `plant.parameters(rate, nodes)` with `options`
/// (tracked_output and references are set from the plant), certifies the
/// plant's design table at `nodes` the same way, and simulates both, each
/// with an integrator from `make_integrator`. Throws InputError for bad
/// nodes, rate or options (as Synthesize does).
PlantSynthesisReport SynthesizePlantTable(const RegisteredPlant& plant, const std::vector<double>& nodes,
                                          double rate, SynthesisOptions options, LmiSolver& solver,
                                          const std::function<std::unique_ptr<Integrator>()>& make_integrator);

}  // namespace lpv

#endif  // LPV_PLANT_PLANT_SYNTHESIS_H_
