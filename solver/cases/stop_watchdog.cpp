#include "solver/cases/stop_watchdog.hpp"

#include <unistd.h>

#include <string>

namespace fsidoe::cases {
namespace {

// How often the watchdog looks at the flag: a small part of the second a stop may take.
constexpr std::chrono::milliseconds kPoll{20};

}  // namespace

StopWatchdog::StopWatchdog(std::function<bool()> stop_requested, std::chrono::milliseconds grace,
                           int exit_code)
    : stop_requested_(std::move(stop_requested)), grace_(grace), exit_code_(exit_code) {
  thread_ = std::thread([this] { watch(); });
}

StopWatchdog::~StopWatchdog() {
  done_ = true;
  thread_.join();
}

void StopWatchdog::watch() {
  while (!done_ && !stop_requested_()) std::this_thread::sleep_for(kPoll);
  const auto deadline = std::chrono::steady_clock::now() + grace_;
  while (!done_ && std::chrono::steady_clock::now() < deadline) std::this_thread::sleep_for(kPoll);
  if (done_ || finishing_) return;
  // The main thread is inside a computation it cannot leave: end here. write(2) and _exit, as the main
  // thread's state (streams, MPI, PETSc) is in use and must not be touched.
  const std::string message =
      "stopped by SIGTERM during step " + std::to_string(step_.load()) +
      ", whose fluid solve could not be interrupted within " + std::to_string(grace_.count()) +
      " ms: no checkpoint written for it (exit code " + std::to_string(exit_code_) +
      "; a new attempt resumes from an earlier checkpoint.bin, if any, or starts afresh)\n";
  [[maybe_unused]] const ssize_t written = ::write(STDERR_FILENO, message.data(), message.size());
  ::_exit(exit_code_);
}

}  // namespace fsidoe::cases
