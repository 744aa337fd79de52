// The one place that turns a campaign's "executor" block into an executor, for `fsidoe run`, `fsidoe cancel`
// and the web server's cancel alike.
#pragma once

#include <filesystem>
#include <memory>

#include "engine/campaign/campaign.hpp"
#include "engine/executors/executor.hpp"
#include "engine/log/logger.hpp"

namespace fsidoe::executors {

// `fsidoe_executable` is what the local executor runs as the supervisor (`fsidoe __supervise ...`):
// /proc/self/exe in fsidoe itself. Construct it before starting threads (the local executor blocks
// SIGCHLD, and threads inherit the mask). `log` takes the executor's warnings (a silent batch controller).
std::unique_ptr<Executor> make_executor(const campaign::Executor& settings,
                                        const std::filesystem::path& fsidoe_executable, log::Logger log);

}  // namespace fsidoe::executors
