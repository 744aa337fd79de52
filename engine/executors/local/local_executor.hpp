// Runs attempts on this machine, each under a supervisor (executors/local/supervisor.hpp) in a session of its
// own: the solver survives a kill -9 of fsidoe, and a restarted fsidoe adopts it instead of re-running it.
#pragma once

#include <csignal>
#include <filesystem>

#include "engine/executors/executor.hpp"

namespace fsidoe::executors {

class LocalExecutor : public Executor {
 public:
  // `supervisor` is the fsidoe executable (run as `fsidoe __supervise ...`); /proc/self/exe stays valid
  // even when the file is rebuilt while a campaign runs. Blocks SIGCHLD in the calling
  // thread (threads created later inherit it), so that wait_for_activity wakes as soon as a supervisor exits.
  // The solvers run at niceness `nice` (see supervise).
  explicit LocalExecutor(std::filesystem::path supervisor, int nice = 0);

  std::string name() const override { return "local"; }
  std::string host() const override;
  Job launch(const LaunchSpec& spec) override;
  std::optional<Job> adopt(const AttemptFiles& files) override;
  bool was_started(const AttemptFiles& files) const override;
  std::optional<ExitStatus> poll(const Job& job, bool& gone) override;
  void terminate(const Job& job) override;
  void kill(const Job& job) override;
  void wait_for_activity(double max_seconds) override;

 private:
  std::filesystem::path supervisor_;
  int nice_;
  sigset_t sigchld_;
};

// What /proc/PID/stat says of a live process. The start time (clock ticks since boot, field 22) makes,
// with the pid, its identity.
struct ProcessStat {
  long parent = 0, session = 0;
  unsigned long long start_time = 0;
};
std::optional<ProcessStat> process_stat(std::int64_t pid);
std::optional<unsigned long long> process_start_time(std::int64_t pid);

}  // namespace fsidoe::executors
