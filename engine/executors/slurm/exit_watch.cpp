#include "engine/executors/slurm/exit_watch.hpp"

#include <poll.h>
#include <sys/inotify.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <thread>

namespace fsidoe::executors {

ExitWatch::ExitWatch() : fd_(::inotify_init1(IN_NONBLOCK | IN_CLOEXEC)) {}

ExitWatch::~ExitWatch() {
  if (fd_ >= 0) ::close(fd_);
}

void ExitWatch::watch(const std::filesystem::path& directory) {
  if (fd_ < 0 || watches_.count(directory.string())) return;
  // Out of watches (fs.inotify.max_user_watches): that directory is only looked at on the timed polls.
  const int wd = ::inotify_add_watch(fd_, directory.c_str(), IN_MOVED_TO);
  if (wd >= 0) watches_[directory.string()] = wd;
}

void ExitWatch::unwatch(const std::filesystem::path& directory) {
  const auto it = watches_.find(directory.string());
  if (it == watches_.end()) return;
  ::inotify_rm_watch(fd_, it->second);
  watches_.erase(it);
}

void ExitWatch::wait(double max_seconds) {
  if (fd_ < 0) {
    std::this_thread::sleep_for(std::chrono::duration<double>(max_seconds));
    return;
  }
  pollfd p{fd_, POLLIN, 0};
  if (::poll(&p, 1, static_cast<int>(std::ceil(max_seconds * 1e3))) <= 0) return;
  alignas(inotify_event) char events[4096];
  while (::read(fd_, events, sizeof events) > 0) {
  }
}

}  // namespace fsidoe::executors
