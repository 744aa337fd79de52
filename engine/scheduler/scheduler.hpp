// Drives a campaign to completion: launches pending points on the executor as slots allow, follows their
// progress, enforces timeouts, classifies how each attempt ended, retries per class, honours cancel and
// pause, and after a restart adopts or ingests what a killed predecessor left running.
#pragma once

#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "engine/campaign/campaign.hpp"
#include "engine/executors/executor.hpp"
#include "engine/store/store.hpp"

namespace fsidoe::scheduler {

struct Options {
  std::filesystem::path runs_directory;  // the store's runs/ (store::RunsLayout)
  std::vector<std::string> solver;       // the solver command before "POINT.json --out DIR"
  std::vector<std::string> mpirun = {"mpirun"};
  double poll_interval_s = 0.2;      // longest wait between looks at adopted jobs and progress files
  double progress_interval_s = 1.0;  // at most one progress row per attempt per interval
};

// What the scheduler tells whoever watches (the CLI's progress bar).
struct Observer {
  std::function<void(const store::PointRow&, const store::AttemptRow&, const store::AttemptEnd&)> on_end;
  std::function<void(const store::PointRow&, const store::AttemptRow&)> on_start;
  std::function<void(const store::Counts&)> on_tick;
  std::function<void(bool paused)> on_pause;  // the campaign was paused or resumed (or found paused)
};

// How an attempt ended, from the solver's exit and the files it left (docs/architecture.md, "The process
// boundary").
struct Classification {
  store::Outcome outcome;
  bool retryable;
  std::string message;
};
Classification classify(const executors::ExitStatus& status, bool gone, bool timed_out, bool cancelled);

// Reads DIR/result.json and checks it carries every objective as a finite number.
// Returns nothing (and why in `problem`) when the file is missing, partial or not a converged result.
std::optional<store::ResultRow> read_result(const std::filesystem::path& directory,
                                            const std::vector<std::string>& objectives, std::string& problem);

// The point file the solver reads, from the campaign and a stored point.
nlohmann::json point_file(const campaign::Campaign& campaign, const store::PointRow& point);

class Scheduler {
 public:
  // The wait before launching again after the backend could not take a job (a silent batch controller).
  static constexpr double kLaunchBackoff_s = 5.0;

  Scheduler(store::Store& store, const campaign::Campaign& campaign, store::CampaignRow row,
            executors::Executor& executor, Options options, Observer observer = {});

  // Runs until no point is pending or running (while the campaign is paused it launches none and waits for
  // its resume). Returns the final counts.
  store::Counts run();

 private:
  struct Running {
    store::PointRow point;
    store::AttemptRow attempt;
    executors::Job job;
    double deadline = 0;
    double kill_at = 0;  // SIGKILL after the grace period once terminated
    bool timed_out = false, cancelled = false;
    std::uintmax_t progress_offset = 0;
    double last_progress_write = 0;
    nlohmann::json last_progress;
  };

  void recover();
  // False when the point may not be launched now (paused or cancelled, or not pending any more).
  bool launch(const store::PointRow& point);
  bool ingest_existing(const store::PointRow& point);
  void follow(Running& r);
  void finish(Running& r, const executors::ExitStatus& status, bool gone);
  void stop(Running& r, bool cancelled, double now);
  int counted_tries(const Running& r);
  std::filesystem::path point_directory(const store::PointRow& point) const;
  int slots_in_use() const;

  store::Store& store_;
  const campaign::Campaign& campaign_;
  store::CampaignRow row_;
  executors::Executor& executor_;
  Options options_;
  Observer observer_;
  std::map<store::Id, Running> running_;  // by attempt id
  double launch_paused_until_ = 0;
};

// The last `max_bytes` of a file (the stderr tail kept with an attempt).
std::string file_tail(const std::filesystem::path& path, size_t max_bytes);

}  // namespace fsidoe::scheduler
