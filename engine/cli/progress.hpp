// What `fsidoe run` shows while it runs: log lines (engine/log/logger.hpp) as points start and end, and on
// a terminal a progress bar redrawn in place instead of a line per started or finished point.
#pragma once

#include <chrono>

#include "engine/campaign/campaign.hpp"
#include "engine/log/logger.hpp"
#include "engine/scheduler/scheduler.hpp"

namespace fsidoe::cli {

class Progress {
 public:
  // `bar`: draw the progress bar (stdout is a terminal, and not -q).
  Progress(const campaign::Campaign& campaign, const store::Counts& initial, bool bar, log::Logger log);
  scheduler::Observer observer();
  // The final count of the run: printed plainly, whatever the verbosity (the summary -q keeps).
  void finish(const store::Counts& counts);

 private:
  void draw(const store::Counts& counts);
  std::string eta(const store::Counts& counts) const;

  const campaign::Campaign& campaign_;
  bool bar_;
  log::Logger log_;
  int finished_at_start_;
  int finished_this_run_ = 0;
  std::chrono::steady_clock::time_point started_ = std::chrono::steady_clock::now();
};

}  // namespace fsidoe::cli
