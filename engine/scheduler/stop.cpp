#include "engine/scheduler/stop.hpp"

#include "engine/scheduler/run_lock.hpp"

namespace fsidoe::scheduler {

StopReport stop_orphaned_attempts(store::Store& store, const store::CampaignRow& campaign,
                                  const store::RunsLayout& runs, executors::Executor& executor) {
  StopReport report;
  std::filesystem::create_directories(runs.campaign(campaign.name));
  const RunLock lock(runs.lock(campaign.name));
  report.runner_alive = !lock.held();
  if (report.runner_alive) return report;
  for (const auto& [point, attempt] : store.running_attempts(campaign.id)) {
    if (auto job = executor.adopt({runs.point(campaign.name, point.label), attempt.number})) {
      executor.terminate(*job);
      ++report.terminated;
    }
  }
  return report;
}

}  // namespace fsidoe::scheduler
