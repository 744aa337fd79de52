// Executors run one solver process per point attempt and tell when it has ended. The files of an attempt
// live in the point's directory, so a restarted fsidoe can find and adopt what a killed one started.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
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
  // What a batch system's executor adds: the job script and the job id it got.
  std::filesystem::path script() const {
    return directory / ("attempt-" + std::to_string(attempt) + ".sbatch");
  }
  std::filesystem::path job_id() const {
    return directory / ("attempt-" + std::to_string(attempt) + ".jobid");
  }
};

struct LaunchSpec {
  AttemptFiles files;
  std::string job_name;              // campaign + point key: unique, stable across restarts
  std::vector<std::string> command;  // the full argv (mpirun ... fsi-solve POINT.json --out DIR)
  int ranks = 1;
  double time_limit_s =
      0;  // a batch system's limit for the job (0: none); the scheduler's timeout comes first
};

// A running attempt as the executor knows it; `process` is what terminate/kill act on.
struct Job {
  AttemptFiles files;
  std::int64_t process = 0;  // local: the supervisor's pid (also its process group)
  std::string job_id;        // a batch system's job id; empty locally
};

struct ExitStatus {
  std::optional<int> exit_code;  // the solver's exit code when it exited
  std::optional<int> signal;     // the signal that ended it otherwise
  bool time_limit = false;       // a batch system ended it at its time limit
  std::string cause;             // a batch system's final state of the job (TIMEOUT, CANCELLED, ...)
  bool no_space = false;         // its records could not be written: the device (or a quota) was full
};

// The exit code of a solver (and of the local supervisor) that could not write its files for want of space
// (sysexits' EX_TEMPFAIL): the attempt is tried again once there is space, and does not count.
inline constexpr int kNoSpaceExitCode = 75;

// The exit record DIR/attempt-N.exit: exactly "exit CODE" (0-255) or "signal N" (1-64) and a newline.
// Nothing while it is missing, partial or anything else (the supervisor writes it whole, atomically).
std::optional<ExitStatus> read_exit_file(const std::filesystem::path& path);

// Up to `max_bytes` of a file in an attempt's directory, where the solver writes too, from byte `offset`
// (a negative one counts from the end: -4096 is the last 4 KiB). Only a regular file is read: nothing for a
// missing file, a FIFO or device (which would block the reader) or a symbolic link (to elsewhere).
std::optional<std::string> read_attempt_file(const std::filesystem::path& path, std::int64_t offset,
                                             std::size_t max_bytes);

// Thrown by launch when the backend cannot take the job now (a batch controller that does not answer):
// the point stays pending and is tried again later, never marked failed for it.
struct Unavailable : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class Executor {
 public:
  virtual ~Executor() = default;
  virtual std::string name() const = 0;
  virtual std::string host() const = 0;

  // Whether the executor starts the MPI ranks itself (srun): then the command carries no mpirun.
  virtual bool launches_ranks() const { return false; }
  // Whether one more job may be launched now (a batch queue's limit on pending jobs).
  virtual bool can_launch() { return true; }
  // How long after an attempt's row was written it may still turn out to have been started (was_started):
  // after a kill -9, a restart waits that long before it calls an attempt lost and runs the point again.
  virtual double start_grace_s(const AttemptFiles&) const { return 2.0; }

  virtual Job launch(const LaunchSpec& spec) = 0;
  // After a restart: the job of an attempt whose files say it was started and is still alive.
  virtual std::optional<Job> adopt(const AttemptFiles& files) = 0;
  // Whether an attempt's process was ever started (local: its pid file exists; Slurm: it was submitted).
  virtual bool was_started(const AttemptFiles& files) const = 0;
  // How the job ended, or nothing while it runs. `gone` is set when the process vanished without
  // recording its exit (killed together with its supervisor, a batch job ended without its exit file).
  virtual std::optional<ExitStatus> poll(const Job& job, bool& gone) = 0;
  // Whether the job still waits in a batch queue: its timeout runs from its start, not its submission.
  virtual bool is_queued(const Job&) { return false; }
  virtual void terminate(const Job& job) = 0;  // SIGTERM: the solver checkpoints and stops (exit 4)
  virtual void kill(const Job& job) = 0;       // SIGKILL to the whole job
  // Blocks until a job may have changed state or `max_seconds` passed.
  virtual void wait_for_activity(double max_seconds) = 0;
};

}  // namespace fsidoe::executors
