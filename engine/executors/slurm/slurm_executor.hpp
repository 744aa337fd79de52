// Runs attempts as Slurm batch jobs, one job per attempt: `sbatch --parsable` of a job script that runs
// `srun --mpi=pmix SOLVER POINT.json --out DIR` and records the solver's exit code in DIR/attempt-N.exit,
// the same file the local supervisor writes. Jobs are followed with one `squeue` call for all of them at a
// time, rate-limited, and a controller that does not answer only delays things: no attempt ends for it.
// A restarted fsidoe finds its jobs by the id file written beside the attempt, or by job name and comment
// in the queue when it was killed between sbatch and that file: a job is never submitted twice.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "engine/executors/executor.hpp"
#include "engine/executors/slurm/exit_watch.hpp"
#include "engine/log/logger.hpp"

namespace fsidoe::executors {

struct SlurmSettings {
  std::string partition, account;  // empty: the cluster's defaults
  std::optional<int> max_queued;   // at most this many of our jobs pending in the queue at once
  double poll_interval_s = 1.0;    // squeue at most this often
  double command_timeout_s = 20;   // an sbatch/squeue/scancel slower than this counts as no answer
  double max_backoff_s = 30;       // the longest wait between squeue retries of a silent controller
  log::Logger log;                 // its warnings: a silent controller, a refused scancel
};

// One job as squeue shows it.
struct QueueEntry {
  std::string state, name, comment;
};

// squeue --noheader --format=%i|%T|%j|%k output, by job id. Malformed lines are skipped.
std::map<std::string, QueueEntry> parse_queue(const std::string& text);

// How a job in `state` ended, or nothing while it is alive (pending, running, requeued, suspended...).
// A job that ended without recording its exit code reaches the scheduler as this (with `cause` = state).
std::optional<ExitStatus> job_ending(const std::string& state);

// The job script of one attempt: the srun line and the atomic write of the exit record, with the job name
// in a comment line for a restarted fsidoe to look the job up by.
std::string job_script(const LaunchSpec& spec);
// The sbatch command line that submits it (options there, not as #SBATCH lines: paths may hold spaces).
std::vector<std::string> sbatch_arguments(const LaunchSpec& spec, const SlurmSettings& settings);

// The job's comment: "fsidoe:" and the attempt's exit file, which names the attempt uniquely.
std::string job_comment(const AttemptFiles& files);

class SlurmExecutor : public Executor {
 public:
  explicit SlurmExecutor(SlurmSettings settings);

  std::string name() const override { return "slurm"; }
  std::string host() const override;
  bool launches_ranks() const override { return true; }
  bool can_launch() override;
  double start_grace_s(const AttemptFiles& files) const override;
  Job launch(const LaunchSpec& spec) override;
  std::optional<Job> adopt(const AttemptFiles& files) override;
  bool was_started(const AttemptFiles& files) const override;
  std::optional<ExitStatus> poll(const Job& job, bool& gone) override;
  bool is_queued(const Job& job) override;
  void terminate(
      const Job& job) override;        // SIGTERM to the job's steps (the solver); a pending job is cancelled
  void kill(const Job& job) override;  // scancel, retried while the controller does not answer
  void wait_for_activity(double max_seconds) override;

 private:
  // Takes a new look at the queue when the last one is older than the poll interval (or the back-off of a
  // silent controller). Returns whether the snapshot in queue_ is usable.
  bool refresh() const;
  std::optional<std::string> find_job(const AttemptFiles& files) const;
  void cancel_unanswered() const;
  // For a failed exit record: whether the job's final state is known (or not to be had), copied into
  // `status` as its cause. False while the job is still completing, and once it is seen requeued (the
  // record, its stopped run's, is removed: the job runs again and records anew).
  bool final_state(const Job& job, const std::string& id, ExitStatus& status);
  // Whether the ended state of job `id` in the latest look was shown by an earlier look too (a requeued
  // job passes through FAILED on its way back to PENDING); the first such look is kept until the state
  // changes.
  bool settled_ending(const std::string& id);
  std::string job_id(const Job& job) const;
  void retry_cancels();
  void forget(const Job& job, const std::string& id);  // an ended job

  SlurmSettings settings_;
  mutable std::map<std::string, QueueEntry> queue_;  // our jobs in the queue, by id
  mutable double queue_taken_at_ = -1;               // when queue_ was read; < 0: never
  mutable double next_refresh_ = 0, backoff_s_ = 0;
  mutable bool last_look_ok_ = false;
  std::map<std::string, double> submitted_at_;  // our live jobs: id -> when sbatch returned it (0: adopted)
  // Submissions that failed on our side (no answer in time) but may have reached the controller: comment ->
  // {job name, until when to look}. Such a job belongs to an attempt already given up: it is cancelled.
  mutable std::map<std::string, std::pair<std::string, double>> unanswered_;
  std::map<std::string, double> cancels_;  // job id -> when to retry a scancel that failed
  ExitWatch exit_watch_;
  std::map<std::string, double> failed_seen_at_;  // job id -> when its failed exit record was first read
  std::map<std::string, double>
      ended_seen_at_;  // job id -> when the first look that showed it ended was taken
};

}  // namespace fsidoe::executors
