// What `fsidoe run` shows while it runs: a redrawn progress bar on a terminal, plain lines otherwise.
#pragma once

#include <chrono>

#include "engine/campaign/campaign.hpp"
#include "engine/scheduler/scheduler.hpp"

namespace fsidoe::cli {

class Progress {
 public:
  Progress(const campaign::Campaign& campaign, const store::Counts& initial, bool terminal);
  scheduler::Observer observer();
  void finish(const store::Counts& counts);

 private:
  void draw(const store::Counts& counts);
  std::string eta(const store::Counts& counts) const;

  const campaign::Campaign& campaign_;
  bool terminal_;
  int finished_at_start_;
  int finished_this_run_ = 0;
  std::chrono::steady_clock::time_point started_ = std::chrono::steady_clock::now();
};

}  // namespace fsidoe::cli
