#include "scheduler/run_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

namespace fsidoe::scheduler {

RunLock::RunLock(const std::filesystem::path& path) {
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ >= 0 && ::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    ::close(fd_);
    fd_ = -1;
  }
}

RunLock::~RunLock() {
  if (fd_ >= 0) ::close(fd_);
}

}  // namespace fsidoe::scheduler
