// Running a campaign (issue 5 item 4): the runs of one shard, spread over
// worker threads, each with its own integrator (one CVODE instance per
// worker: SUNDIALS objects are not shared between threads). Results come
// back in run-index order and do not depend on the thread count or the
// sharding, because every run draws from its own seeded generator.
//
// Shard i of N (0 <= i < N) takes the runs whose index is i mod N, so that
// any batch scheduler can spread a campaign over N machines; MergeResults
// (campaign_result.h) joins their result documents.
#ifndef LPV_CAMPAIGN_CAMPAIGN_RUNNER_H_
#define LPV_CAMPAIGN_CAMPAIGN_RUNNER_H_

#include <cstddef>
#include <vector>

#include "lpv/campaign/campaign.h"
#include "lpv/campaign/campaign_result.h"
#include "lpv/core/progress.h"

namespace lpv {

struct CampaignRunOptions {
  std::size_t threads = 1;  ///< >= 1
  std::size_t shard = 0;    ///< < shards
  std::size_t shards = 1;   ///< >= 1
  /// Receives a line about every 5 % of the shard's runs ("campaign: 120 of
  /// 500 runs, 3 failed"), from the workers under a lock; empty: silent.
  ProgressSink progress;
};

/// Runs the shard's runs of `campaign` (the lesson's loop or a model's). Throws
/// InputError for invalid options; a failed simulation is a failed run.
std::vector<CampaignResult> RunCampaign(const Campaign& campaign, const CampaignRunOptions& options);

}  // namespace lpv

#endif  // LPV_CAMPAIGN_CAMPAIGN_RUNNER_H_
