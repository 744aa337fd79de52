#include "web/runner.hpp"

#include <fcntl.h>

#include <fstream>
#include <stdexcept>
#include <vector>

#include "engine/process/spawn.hpp"
#include "engine/scheduler/run_lock.hpp"
#include "engine/store/layout.hpp"

namespace fsidoe::web {
namespace {

namespace fs = std::filesystem;

// A runner as if started from a shell, in a session of its own and nobody's child here (the helper resets
// the signal mask and actions the server's threads have: SIGCHLD blocked by the local executor, SIGINT and
// SIGTERM under `fsidoe serve`). Nothing else of the server's leaks into it: not its listening socket (the
// port would stay taken), not a campaign lock of the `fsidoe run` it lives in.
std::int64_t spawn_detached(std::vector<std::string> arguments, const fs::path& log) {
  process::SpawnOptions options;
  options.argv = std::move(arguments);
  options.detached = true;
  options.redirects = {process::Redirect::file(0, "/dev/null", O_RDONLY),
                       process::Redirect::file(1, log, O_WRONLY | O_CREAT | O_APPEND),
                       process::Redirect::file(2, log, O_WRONLY | O_CREAT | O_APPEND)};
  try {
    return process::spawn(options);
  } catch (const process::SpawnError& e) {
    throw std::runtime_error(std::string("cannot start a runner: ") + e.what());
  }
}

}  // namespace

nlohmann::json RunnerStart::to_json() const {
  if (!started) return {{"started", false}, {"reason", reason}};
  return {{"started", true}, {"pid", pid}, {"log", log.string()}};
}

RunnerStart start_runner(const RunnerCommand& command, store::Store& store,
                         const store::CampaignRow& campaign) {
  RunnerStart start;
  if (command.fsidoe.empty()) {
    start.reason = "this server starts no runners";
    return start;
  }
  const auto counts = store.counts(campaign.id);
  if (counts.pending + counts.running == 0) {
    start.reason = "no point is pending or running";
    return start;
  }
  const auto runs = store::RunsLayout::beside(store.path());
  fs::create_directories(runs.campaign(campaign.name));
  {
    // A probe only: released before the runner starts, which takes the lock for itself.
    const scheduler::RunLock probe(runs.lock(campaign.name));
    if (!probe.held()) {
      start.reason = "a runner is already running the campaign";
      return start;
    }
  }
  const fs::path spec = runs.spec(campaign.name);
  {
    std::ofstream out(spec);
    out << campaign.spec.dump(2) << "\n";
    if (!out) throw std::runtime_error("cannot start a runner: cannot write " + spec.string());
  }
  std::vector<std::string> arguments = {
      command.fsidoe, "run", spec.string(), "--db", fs::absolute(store.path()).string(), "--no-serve"};
  if (!command.solver.empty()) arguments.insert(arguments.end(), {"--solver", command.solver});
  start.log = runs.runner_log(campaign.name);
  start.pid = spawn_detached(arguments, start.log);
  start.started = true;
  return start;
}

}  // namespace fsidoe::web
