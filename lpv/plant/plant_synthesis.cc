#include "lpv/plant/plant_synthesis.h"

#include <sstream>
#include <utility>

#include "lpv/core/error.h"
#include "lpv/plant/plant_workflows.h"

namespace lpv {

namespace {

SimulationResult Simulate(const RegisteredPlant& plant, const std::shared_ptr<const GainTable>& table,
                          const std::function<std::unique_ptr<Integrator>()>& make_integrator) {
  PlantSimulationRequest request;
  request.table = table;
  request.record = false;
  const std::unique_ptr<Integrator> integrator = make_integrator();
  return plant.simulate(request, *integrator).result;
}

void PrintRun(std::ostream& out, const PlantTableRun& r) {
  const TrackingMetrics& m = r.simulation.metrics;
  out << "  " << r.name << " (" << r.table->grid().size() << " nodes): " << VerdictName(r.certificate.verdict)
      << " (" << CertificateGuaranteeName(r.certificate.guarantee) << ", certified decay "
      << FormatNumber(r.certificate.certified_decay_rate) << " 1/s); CVODE run: RMS error "
      << FormatNumber(m.rms_error) << ", peak |e| " << FormatNumber(m.peak_error) << ", peak |u| "
      << FormatNumber(m.peak_control) << ", saturated " << FormatNumber(m.saturation_time) << " s"
      << (r.simulation.status == SimulationStatus::kCompleted ? "" : " (integration failed)") << "\n";
  for (std::size_t i = 0; i < r.table->grid().size(); ++i) {
    const GainNode& n = r.table->node(i);
    out << "    " << r.table->grid().axis(0).name << "=" << r.table->grid().axis(0).points[i] << ":";
    for (Eigen::Index c = 0; c < n.K.cols(); ++c) {
      out << (c == 0 ? " k" : ", k") << c + 1 << " " << FormatNumber(n.K(0, c));
    }
    if (n.Kr.size() > 0) out << ", kr " << FormatNumber(n.Kr(0, 0));
    out << "\n";
  }
}

}  // namespace

const PlantTableRun* PlantSynthesisReport::synthesized() const {
  return runs.size() > 1 ? &runs.front() : nullptr;
}

std::string PlantSynthesisReport::FullReport() const {
  std::ostringstream out;
  out << "synthesize " << plant_name << " (|rho'| <= " << FormatNumber(rate) << " /s, decay "
      << FormatNumber(decay_rate) << " /s, " << lyapunov.ToString() << " Y, W): " << synthesis.summary << "\n";
  for (const PlantTableRun& run : runs) PrintRun(out, run);
  return out.str();
}

PlantSynthesisReport SynthesizePlantTable(const RegisteredPlant& plant, const std::vector<double>& nodes,
                                          double rate, SynthesisOptions options, LmiSolver& solver,
                                          const std::function<std::unique_ptr<Integrator>()>& make_integrator) {
  const GainTable design = plant.design_table(nodes);
  if (plant.tracked_output.size() > 0) {
    options.tracked_output = plant.tracked_output;
    options.references = design.references();
  }
  const ParameterSet parameters = plant.parameters(rate, nodes);
  PlantSynthesisReport report;
  report.plant_name = plant.name;
  report.rate = rate;
  report.decay_rate = options.decay_rate;
  report.lyapunov = options.lyapunov;
  report.synthesis = Synthesize(plant.state_matrix, plant.input_matrix, parameters, design.states(), design.inputs(),
                                plant.title, solver, options);
  const SynthesisReport& s = report.synthesis;
  if (s.table) report.runs.push_back({"synthesised table", s.table, s.closed_loop, Simulate(plant, s.table, make_integrator)});
  CertifyOptions certify = options.certify;
  certify.lyapunov = options.lyapunov;
  certify.decay_rate = options.decay_rate;
  auto table = std::make_shared<const GainTable>(design);
  const CertifyReport c = Certify(*PlantClosedLoop(plant, design), parameters, solver, certify);
  report.runs.push_back({plant.design_name, table, c, Simulate(plant, table, make_integrator)});
  return report;
}

}  // namespace lpv
