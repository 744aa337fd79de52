// Starting a campaign's runner from the server (POST /api/campaigns, POST .../retry): `fsidoe run SPEC.json
// --db STORE --no-serve [--solver S]` as a process of its own session that is not the server's child, so
// that it outlives the server and never becomes its zombie. One runner per campaign is the RunLock's job.
#pragma once

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "engine/store/store.hpp"

namespace fsidoe::web {

struct RunnerCommand {
  std::string fsidoe;  // the executable run as `fsidoe run`; empty: this server starts no runners
  std::string solver;  // passed as --solver; empty: `run`'s own default
};

struct RunnerStart {
  bool started = false;
  std::string reason;         // why not, when not started
  std::int64_t pid = 0;       // the runner's pid, when started
  std::filesystem::path log;  // its stdout and stderr, appended
  nlohmann::json to_json() const;
};

// Starts a runner for the campaign when it has pending or running points and no runner holds its lock;
// the stored spec is written to runs/CAMPAIGN/campaign.json for it (store::RunsLayout). Throws
// std::runtime_error when the process cannot be started.
RunnerStart start_runner(const RunnerCommand& command, store::Store& store,
                         const store::CampaignRow& campaign);

}  // namespace fsidoe::web
