// A small file system for tests of full and read-only devices: a tmpfs of a given size, mounted in a mount
// namespace of this process's own (unshare), so that nothing outside this process and its children sees it
// and no mount outlives them; unmounted again when this goes out of scope. Needs root (CAP_SYS_ADMIN), as
// the tests have here and in CI.
#pragma once

#include <fcntl.h>
#include <sched.h>
#include <sys/mount.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>

namespace fsidoe::testing_tools {

class SmallFilesystem {
 public:
  SmallFilesystem(const std::filesystem::path& at, std::size_t bytes, bool read_only = false) : at_(at) {
    std::filesystem::create_directories(at_);
    if (::unshare(CLONE_NEWNS) != 0) fail("unshare(CLONE_NEWNS)");
    // Private: a mount made now is not propagated back to the namespace this process came from.
    if (::mount(nullptr, "/", nullptr, MS_REC | MS_PRIVATE, nullptr) != 0) fail("making / private");
    const std::string options = "size=" + std::to_string(bytes) + ",mode=0755";
    if (::mount("tmpfs", at_.c_str(), "tmpfs", read_only ? MS_RDONLY : 0, options.c_str()) != 0)
      fail("mounting a tmpfs on " + at_.string());
  }
  ~SmallFilesystem() { ::umount2(at_.c_str(), MNT_DETACH); }
  SmallFilesystem(const SmallFilesystem&) = delete;
  SmallFilesystem& operator=(const SmallFilesystem&) = delete;

  // Takes every free byte with a filler file: the next write of data fails with ENOSPC.
  void fill() const {
    const int fd = ::open(filler().c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0600);
    if (fd < 0) fail("creating " + filler().string());
    const std::string block(4096, 'x');
    while (::write(fd, block.data(), block.size()) > 0) {
    }
    ::close(fd);
  }
  void unfill() const { std::filesystem::remove(filler()); }

 private:
  std::filesystem::path filler() const { return at_ / ".filler"; }
  [[noreturn]] static void fail(const std::string& what) {
    throw std::runtime_error("small file system for the test: " + what + ": " + std::strerror(errno) +
                             " (these tests need root)");
  }

  std::filesystem::path at_;
};

}  // namespace fsidoe::testing_tools
