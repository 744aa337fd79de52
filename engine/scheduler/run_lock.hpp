// One runner per campaign and store: an exclusive flock on runs/CAMPAIGN/.lock that dies with its holder,
// even under kill -9. Whoever holds it drives the campaign's points; others only read or signal.
#pragma once

#include <filesystem>

namespace fsidoe::scheduler {

class RunLock {
 public:
  // Tries for up to `wait_s`: a runner killed while it was starting a supervisor leaves its lock with the
  // half-started child (which shares the lock's file until its exec) for a moment.
  explicit RunLock(const std::filesystem::path& path, double wait_s = 0);
  ~RunLock();
  RunLock(const RunLock&) = delete;
  RunLock& operator=(const RunLock&) = delete;

  bool held() const { return fd_ >= 0; }

 private:
  int fd_ = -1;
};

}  // namespace fsidoe::scheduler
