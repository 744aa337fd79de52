#include "engine/executors/make_executor.hpp"

#include "engine/executors/local/local_executor.hpp"
#include "engine/executors/slurm/slurm_executor.hpp"

namespace fsidoe::executors {

std::unique_ptr<Executor> make_executor(const campaign::Executor& settings,
                                        const std::filesystem::path& fsidoe_executable, log::Logger log) {
  if (settings.backend == "slurm") {
    SlurmSettings slurm;
    slurm.partition = settings.partition;
    slurm.account = settings.account;
    slurm.max_queued = settings.max_queued;
    slurm.log = std::move(log);
    return std::make_unique<SlurmExecutor>(slurm);
  }
  if (settings.backend == "local") return std::make_unique<LocalExecutor>(fsidoe_executable, settings.nice);
  throw std::invalid_argument("unknown executor backend \"" + settings.backend + "\"");
}

}  // namespace fsidoe::executors
