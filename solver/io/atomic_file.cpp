#include "solver/io/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>

namespace fsidoe::io {
namespace {

std::system_error failure(int error, const std::filesystem::path& path, const std::string& step) {
  return std::system_error(error, std::generic_category(),
                           "cannot write " + path.string() + " (" + step + ")");
}

// A new file beside `path`, named after it and this process; O_EXCL, so that two writers never share one.
int create_temporary(const std::filesystem::path& path, std::string& name) {
  const std::string stem = path.string() + ".tmp." + std::to_string(::getpid());
  for (int n = 0;; ++n) {
    name = n == 0 ? stem : stem + "." + std::to_string(n);
    const int fd = ::open(name.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC | O_NOFOLLOW, 0666);
    if (fd >= 0 || errno != EEXIST || n == 99) return fd;
  }
}

// False (with errno set) when a write fails; a short write is continued.
bool write_all(int fd, const std::string& content) {
  const char* data = content.data();
  size_t left = content.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, data, left);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return false;
    data += n;
    left -= static_cast<size_t>(n);
  }
  return true;
}

}  // namespace

bool is_no_space(const std::error_code& error) {
  return error == std::errc::no_space_on_device || error == std::error_code(EDQUOT, std::generic_category());
}

void write_atomically(const std::filesystem::path& path, const std::string& content) {
  std::string temporary;
  const int fd = create_temporary(path, temporary);
  if (fd < 0) throw failure(errno, path, "create " + temporary);
  const auto abandon = [&](const std::string& step) {
    const int error = errno;
    ::close(fd);
    ::unlink(temporary.c_str());
    return failure(error, path, step + " " + temporary);
  };
  if (!write_all(fd, content)) throw abandon("write to");
  if (::fsync(fd) != 0) throw abandon("fsync of");
  // close reports the errors that some file systems (NFS) defer to it.
  if (::close(fd) != 0) {
    const int error = errno;
    ::unlink(temporary.c_str());
    throw failure(error, path, "close of " + temporary);
  }
  if (::rename(temporary.c_str(), path.c_str()) != 0) {
    const int error = errno;
    ::unlink(temporary.c_str());
    throw failure(error, path, "rename of " + temporary);
  }
  // The rename is durable once the directory is: without this a power cut may bring the old file back.
  const auto directory = path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
  const int dir_fd = ::open(directory.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir_fd < 0) throw failure(errno, path, "open of the directory " + directory.string());
  // EINVAL: a file system that cannot sync directories (some FUSE ones): there is nothing more to do.
  if (::fsync(dir_fd) != 0 && errno != EINVAL) {
    const int error = errno;
    ::close(dir_fd);
    throw failure(error, path, "fsync of the directory " + directory.string());
  }
  ::close(dir_fd);
}

}  // namespace fsidoe::io
