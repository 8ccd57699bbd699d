#include "lpv/campaign/campaign_runner.h"

#include <atomic>
#include <exception>
#include <memory>
#include <mutex>
#include <thread>

#include "lpv/campaign/campaign_plant.h"
#include "lpv/campaign/model_campaign.h"
#include "lpv/core/error.h"
#include "lpv/sim/cvode_factory.h"
#include "lpv/sim/rk4_integrator.h"

namespace lpv {

std::vector<CampaignResult> RunCampaign(const Campaign& campaign, const CampaignRunOptions& options) {
  const char* source = "campaign options";
  if (options.threads < 1 || options.threads > 256) ThrowInputError(source, "--threads", "must be in 1..256");
  if (options.shards < 1 || options.shard >= options.shards) {
    ThrowInputError(source, "--shard", "must be i/N with 0 <= i < N",
                    std::to_string(options.shard) + "/" + std::to_string(options.shards));
  }
  std::vector<const CampaignRun*> mine;
  for (const CampaignRun& run : campaign.runs) {
    if (run.index % options.shards == options.shard) mine.push_back(&run);
  }
  // A registered plant designs its table once per campaign; a model
  // campaign brings its own.
  const RegisteredCampaignPlant* plant = campaign.scenario == "model" ? nullptr : FindCampaignPlant(campaign.scenario);
  if (campaign.scenario != "model" && plant == nullptr) {
    ThrowInputError("campaign", "scenario", "is not a plant registered in this program", campaign.scenario);
  }
  const std::shared_ptr<const GainTable> table = plant != nullptr ? plant->make_table(campaign.nodes) : campaign.table;
  std::vector<CampaignResult> results(mine.size());
  std::atomic<std::size_t> next{0};
  std::mutex error_mutex, progress_mutex;
  std::size_t done = 0, failed = 0;
  std::exception_ptr error;
  auto worker = [&]() {
    try {
      std::unique_ptr<Integrator> integrator;
      if (campaign.integrator == "rk4") {
        integrator = std::make_unique<Rk4Integrator>();
      } else {
        CvodeOptions o;
        o.rtol = campaign.rtol;
        o.atol = campaign.atol;
        integrator = MakeCvodeIntegrator(o);
      }
      for (std::size_t k = next++; k < mine.size(); k = next++) {
        results[k] = plant != nullptr ? plant->run(campaign, *mine[k], table, *integrator)
                                      : RunModelCampaign(campaign, *mine[k], *integrator);
        if (options.progress) {
          const std::lock_guard<std::mutex> lock(progress_mutex);
          ++done;
          failed += results[k].passed ? 0 : 1;
          if (done == mine.size() || done * 20 / mine.size() != (done - 1) * 20 / mine.size()) {
            options.progress("campaign: " + std::to_string(done) + " of " + std::to_string(mine.size()) + " runs, " +
                             std::to_string(failed) + " failed");
          }
        }
      }
    } catch (...) {
      const std::lock_guard<std::mutex> lock(error_mutex);
      if (!error) error = std::current_exception();
      next = mine.size();
    }
  };
  const std::size_t n = std::min(options.threads, std::max<std::size_t>(mine.size(), 1));
  std::vector<std::thread> pool;
  for (std::size_t t = 1; t < n; ++t) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  if (error) std::rethrow_exception(error);
  return results;
}

}  // namespace lpv
