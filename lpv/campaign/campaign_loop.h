// Pieces of a campaign run that every scenario shares (lpv/campaign/
// campaign.h): the faulty scheduling measurement, the sensor model, and the
// run's metrics and verdict from a finished simulation. The lesson's loop
// (examples/lesson/lesson_campaign.h) and a model's loop
// (model_campaign.h) differ only in their plant.
#ifndef LPV_CAMPAIGN_CAMPAIGN_LOOP_H_
#define LPV_CAMPAIGN_CAMPAIGN_LOOP_H_

#include <cstddef>
#include <random>
#include <utility>
#include <vector>

#include "lpv/campaign/campaign.h"
#include "lpv/campaign/campaign_result.h"
#include "lpv/sim/closed_loop_simulator.h"

namespace lpv {

/// True when a fault of `kind` is active at t (s); its fault in *fault.
bool FaultActive(const CampaignRun& run, CampaignFault::Kind kind, double t, const CampaignFault** fault = nullptr);

/// The raw scheduling measurement of a run: the true schedule (one value
/// per parameter) with its faults: a dropout writes NaN (which the
/// conditioner holds), a stuck sensor repeats the values it had when the
/// fault started. One per simulation (it keeps the stuck values).
class FaultySchedule {
 public:
  explicit FaultySchedule(const CampaignRun& run) : run_(run), stuck_values_(run.schedule.size(), 0.0) {}
  /// Writes run.schedule.size() values.
  void Measure(double t, double* rho);

 private:
  const CampaignRun& run_;
  std::vector<double> stuck_values_;
  bool stuck_ = false;
};

/// What the controller measures: the state delayed by run.delay_samples
/// samples, run.sensor_bias on state `bias_state`, Gaussian noise of
/// standard deviation run.sensor_noise on every state (drawn in state order
/// from the run's seed), then the sensor faults (a bias on, or a frozen
/// value of, the fault's state). One per simulation.
class CampaignSensors {
 public:
  CampaignSensors(const CampaignRun& run, std::size_t n_states, std::size_t bias_state);
  /// x, y: n_states values.
  void Measure(double t, const double* x, double* y);

 private:
  const CampaignRun& run_;
  std::size_t n_, bias_state_;
  // The last delay_samples + 1 states, a ring of fixed size (no allocation
  // per sample): slot k % slots holds sample k.
  std::size_t slots_, samples_ = 0;
  std::vector<double> past_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> noise_{0.0, 1.0};
  std::vector<double> stuck_values_;
  std::vector<char> stuck_, stuck_now_;
};

/// The run's metrics (CampaignMetrics) and verdict against the campaign's
/// criteria from a finished simulation (recorded trace). The error is the
/// trace's tracking error (its first reference) or, when the table has no
/// reference, -x of `tracked_state`; envelope violations count the samples
/// whose finite raw schedule leaves [envelope[i].first, envelope[i].second]
/// in some coordinate i; the recovery time is the longest time, after an
/// event (reference and disturbance events, fault starts and ends), until
/// |e| stays within campaign.recovery_tolerance up to the next event.
CampaignResult CampaignResultOf(const Campaign& campaign, const CampaignRun& run, const SimulationResult& sim,
                                std::size_t tracked_state, const std::vector<std::pair<double, double>>& envelope);

}  // namespace lpv

#endif  // LPV_CAMPAIGN_CAMPAIGN_LOOP_H_
