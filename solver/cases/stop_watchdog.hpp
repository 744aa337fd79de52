// The last resort of a requested stop (SIGTERM: a timeout, `fsidoe cancel`): the run checks for it after
// every step and every coupling iteration, but one fluid solve may take minutes (the dense LU of
// thousands of panels, a PETSc solve on a fine grid) and cannot be interrupted. A stop must take effect
// within a second: if the run has not begun to write its checkpoint `grace` after the stop was seen, the
// watchdog ends the process at once, without a checkpoint, with exit code 4 (stopped) and a message
// saying so. The engine retries such a point like any stopped one; it resumes from an earlier
// checkpoint.bin of the same point file if there is one, else from the start.
#pragma once

#include <atomic>
#include <chrono>
#include <functional>
#include <thread>

namespace fsidoe::cases {

class StopWatchdog {
 public:
  // `stop_requested` is polled from the watchdog's own thread: it must be safe to call there (an atomic
  // flag set by a signal handler) and must not communicate (no MPI).
  StopWatchdog(std::function<bool()> stop_requested, std::chrono::milliseconds grace, int exit_code);
  ~StopWatchdog();
  StopWatchdog(const StopWatchdog&) = delete;
  StopWatchdog& operator=(const StopWatchdog&) = delete;

  // The step in progress, for the message.
  void set_step(int step) { step_ = step; }
  // From here on the run writes its checkpoint or its results: it is not cut short any more.
  void finishing() { finishing_ = true; }

 private:
  void watch();

  std::function<bool()> stop_requested_;
  std::chrono::milliseconds grace_;
  int exit_code_;
  std::atomic<int> step_{0};
  std::atomic<bool> finishing_{false}, done_{false};
  std::thread thread_;
};

}  // namespace fsidoe::cases
