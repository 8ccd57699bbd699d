// One run of a verification campaign (lpv/campaign/campaign.h) on the
// lesson's loop: the axis with the run's coefficient factors, actuator lag
// and disturbance, the lesson's conditioner and gain table, the run's
// sensor model (bias, Gaussian noise, delay) and faults, through the
// ClosedLoopSimulator with the caller's integrator (one per worker thread).
#ifndef LPV_EXAMPLES_LESSON_LESSON_CAMPAIGN_H_
#define LPV_EXAMPLES_LESSON_LESSON_CAMPAIGN_H_

#include "lpv/campaign/campaign.h"
#include "lpv/campaign/campaign_result.h"
#include "lpv/schedule/gain_table.h"
#include "lpv/sim/integrator.h"

namespace lpv::lesson {

/// Simulates `run` of `campaign` with `integrator` and its table (made once
/// per campaign by MakeLessonGainTable(campaign.nodes)); the result is
/// judged against the campaign's criteria. Deterministic for the run (its
/// seed), whatever thread calls it. Throws only before the simulation
/// starts (as ClosedLoopSimulator::Run).
CampaignResult RunLessonCampaign(const Campaign& campaign, const CampaignRun& run,
                                 std::shared_ptr<const GainTable> table, Integrator& integrator);

}  // namespace lpv::lesson

#endif  // LPV_EXAMPLES_LESSON_LESSON_CAMPAIGN_H_
