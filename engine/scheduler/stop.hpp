// Cancelling a campaign from outside its runner (`fsidoe cancel`, POST .../cancel): a live `fsidoe run`
// sees the cancel in the store and stops its own solvers; when no runner holds the campaign's lock, the
// solvers it left running are signalled here.
#pragma once

#include <filesystem>

#include "engine/executors/executor.hpp"
#include "engine/store/layout.hpp"
#include "engine/store/store.hpp"

namespace fsidoe::scheduler {

struct StopReport {
  bool runner_alive = false;  // a runner holds the lock and will stop its solvers itself
  int terminated = 0;         // running attempts sent SIGTERM here (none when a runner is alive)
};

// `runs` is the store's runs/ directory, where the campaign's lock and point directories live.
StopReport stop_orphaned_attempts(store::Store& store, const store::CampaignRow& campaign,
                                  const store::RunsLayout& runs, executors::Executor& executor);

}  // namespace fsidoe::scheduler
