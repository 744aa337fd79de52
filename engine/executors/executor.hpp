// Executors run one solver process per point attempt and tell when it has ended. The files of an attempt
// live in the point's directory, so a restarted fsidoe can find and adopt what a killed one started.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace fsidoe::executors {

// Where the files of one attempt live: DIR/attempt-N.{out,err,pid,exit}.
struct AttemptFiles {
  std::filesystem::path directory;
  int attempt = 0;

  std::filesystem::path out() const { return directory / ("attempt-" + std::to_string(attempt) + ".out"); }
  std::filesystem::path err() const { return directory / ("attempt-" + std::to_string(attempt) + ".err"); }
  std::filesystem::path pid() const { return directory / ("attempt-" + std::to_string(attempt) + ".pid"); }
  std::filesystem::path exit() const { return directory / ("attempt-" + std::to_string(attempt) + ".exit"); }
};

struct LaunchSpec {
  AttemptFiles files;
  std::string job_name;              // campaign + point key: unique, stable across restarts
  std::vector<std::string> command;  // the full argv (mpirun ... fsi-solve POINT.json --out DIR)
  int ranks = 1;
};

// A running attempt as the executor knows it; `process` is what terminate/kill act on.
struct Job {
  AttemptFiles files;
  std::int64_t process = 0;  // local: the supervisor's pid (also its process group)
};

struct ExitStatus {
  std::optional<int> exit_code;  // the solver's exit code when it exited
  std::optional<int> signal;     // the signal that ended it otherwise
};

class Executor {
 public:
  virtual ~Executor() = default;
  virtual std::string name() const = 0;
  virtual std::string host() const = 0;

  virtual Job launch(const LaunchSpec& spec) = 0;
  // After a restart: the job of an attempt whose files say it was started and is still alive.
  virtual std::optional<Job> adopt(const AttemptFiles& files) = 0;
  // Whether an attempt's process was ever started (its pid file exists).
  virtual bool was_started(const AttemptFiles& files) const = 0;
  // How the job ended, or nothing while it runs. `gone` is set when the process vanished without
  // recording its exit (killed together with its supervisor).
  virtual std::optional<ExitStatus> poll(const Job& job, bool& gone) = 0;
  virtual void terminate(const Job& job) = 0;  // SIGTERM: the solver checkpoints and stops (exit 4)
  virtual void kill(const Job& job) = 0;       // SIGKILL to the whole job
  // Blocks until a job may have changed state or `max_seconds` passed.
  virtual void wait_for_activity(double max_seconds) = 0;
};

}  // namespace fsidoe::executors
