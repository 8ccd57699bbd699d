#include "examples/lesson/lesson_campaign.h"

#include <algorithm>
#include <cmath>

#include "lpv/campaign/campaign_loop.h"
#include "lpv/schedule/schedule_conditioner.h"
#include "lpv/schedule/scheduled_controller.h"
#include "lpv/sim/closed_loop_simulator.h"
#include "examples/lesson/lesson_axis.h"
#include "examples/lesson/lesson_scenario.h"

namespace lpv::lesson {

namespace {

// The axis with factors on a, b, g, an input disturbance and a first-order
// actuator: parameters p = (rho, d, u_a(t0), t0); within an interval the
// actuator output is u + (u_a(t0) - u) exp(-(t - t0) / tau) exactly.
class CampaignAxisPlant final : public ContinuousPlant {
 public:
  explicit CampaignAxisPlant(const CampaignRun& run)
      : run_(run),
        states_(std::vector<Signal>{{"position", ""}, {"rate", ""}}),
        inputs_(std::vector<Signal>{{"u", ""}}),
        parameters_(std::vector<Signal>{{"rho", ""}, {"disturbance", ""}, {"actuator", ""}, {"t0", "s"}}) {}
  const SignalList& states() const override { return states_; }
  const SignalList& inputs() const override { return inputs_; }
  const SignalList& parameters() const override { return parameters_; }

  void Derivative(double t, const double* x, const double* u, const double* p, double* xdot) const noexcept override {
    const PlantCoefficients c = LessonPlantCoefficients(p[0]);
    const double ua = run_.actuator_tau > 0.0 ? u[0] + (p[2] - u[0]) * std::exp(-(t - p[3]) / run_.actuator_tau) : u[0];
    xdot[0] = x[1];
    xdot[1] = -run_.scale_a * c.a * x[1] - run_.scale_b * c.b * x[0] - kCubicCoefficient * x[0] * x[0] * x[0] +
              run_.scale_g * c.g * (ua + p[1]);
  }

  bool Jacobian(double, const double* x, const double*, const double* p, double* j) const noexcept override {
    const PlantCoefficients c = LessonPlantCoefficients(p[0]);
    j[0] = 0.0;
    j[1] = -run_.scale_b * c.b - 3.0 * kCubicCoefficient * x[0] * x[0];
    j[2] = 1.0;
    j[3] = -run_.scale_a * c.a;
    return true;
  }

 private:
  const CampaignRun& run_;
  SignalList states_, inputs_, parameters_;
};

}  // namespace

CampaignResult RunLessonCampaign(const Campaign& campaign, const CampaignRun& run,
                                 std::shared_ptr<const GainTable> table, Integrator& integrator) {
  CampaignAxisPlant plant(run);
  ScheduleConditioner conditioner(LessonConditionerOptions(campaign.dt));
  ActuatorLimits limits;
  limits.u_min = Eigen::VectorXd::Constant(1, -run.control_limit);
  limits.u_max = Eigen::VectorXd::Constant(1, run.control_limit);
  ScheduledController controller(std::move(table), limits);

  // Faults on the scheduling measurement (campaign_loop.h).
  FaultySchedule schedule(run);
  ClosedLoopSignals signals;
  signals.reference = [&](double t, double* r) { r[0] = run.reference.Evaluate(t); };
  signals.schedule = [&](double t, const double*, double* rho) { schedule.Measure(t, rho); };
  // The plant moves with the true schedule, the run's disturbance and the
  // actuator state carried from interval to interval.
  double ua = 0.0, u_prev = 0.0, t_prev = 0.0;
  bool first = true;
  signals.plant_parameters = [&](double t, const double*, const double*, const double*, double* p) {
    const double u_now = std::clamp(controller.last_unsaturated()[0], -run.control_limit, run.control_limit);
    if (run.actuator_tau > 0.0) {
      if (first) {
        ua = 0.0;
      } else {
        ua = u_prev + (ua - u_prev) * std::exp(-(t - t_prev) / run.actuator_tau);
      }
    }
    first = false;
    u_prev = u_now;
    t_prev = t;
    p[0] = std::clamp(run.schedule[0].Evaluate(t), -1.0, 2.0);  // the plant is defined for rho > -1.25
    p[1] = run.disturbance.Evaluate(t);
    p[2] = ua;
    p[3] = t;
  };
  // Sensors: delay, bias on the position, noise, faults.
  CampaignSensors sensors(run, 2, 0);
  signals.measure = [&](std::size_t, double t, const double* x, double* y) { sensors.Measure(t, x, y); };
  SimulationOptions options;
  options.dt = campaign.dt;
  options.duration = campaign.duration;
  options.tracked_states = {0};
  ClosedLoopSimulator simulator(plant, conditioner, controller, integrator, std::move(signals), options);
  const SimulationResult sim = simulator.Run(Eigen::VectorXd::Zero(2));

  return CampaignResultOf(campaign, run, sim, 0, {{kEnvelopeMin, kEnvelopeMax}});
}

}  // namespace lpv::lesson
