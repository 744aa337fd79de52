// Wakes a waiting scheduler as soon as a job script renames an exit record into a point directory
// (inotify), instead of at its next timed look. Where inotify sees nothing (a shared file system written
// from another node), the timed looks remain.
#pragma once

#include <filesystem>
#include <map>
#include <string>

namespace fsidoe::executors {

class ExitWatch {
 public:
  ExitWatch();
  ~ExitWatch();
  ExitWatch(const ExitWatch&) = delete;
  ExitWatch& operator=(const ExitWatch&) = delete;

  void watch(const std::filesystem::path& directory);
  void unwatch(const std::filesystem::path& directory);
  // Until a file is renamed into a watched directory, or `max_seconds` passed.
  void wait(double max_seconds);

 private:
  int fd_ = -1;
  std::map<std::string, int> watches_;  // directory -> watch descriptor
};

}  // namespace fsidoe::executors
