#include "engine/executors/executor.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <regex>

namespace fsidoe::executors {

std::optional<std::string> read_attempt_file(const std::filesystem::path& path, std::int64_t offset,
                                             std::size_t max_bytes) {
  // O_NONBLOCK: opening a FIFO for reading would otherwise wait for a writer.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_NOFOLLOW | O_CLOEXEC);
  if (fd < 0) return std::nullopt;
  struct stat status {};
  if (::fstat(fd, &status) != 0 || !S_ISREG(status.st_mode)) {
    ::close(fd);
    return std::nullopt;
  }
  const std::int64_t size = status.st_size;
  const std::int64_t start = offset >= 0 ? offset : std::max<std::int64_t>(0, size + offset);
  std::string text;
  if (start < size) {
    text.resize(static_cast<std::size_t>(std::min<std::int64_t>(size - start, max_bytes)));
    std::size_t got = 0;
    while (got < text.size()) {
      const ssize_t n = ::pread(fd, text.data() + got, text.size() - got, start + got);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) break;
      got += static_cast<std::size_t>(n);
    }
    text.resize(got);
  }
  ::close(fd);
  return text;
}

std::optional<ExitStatus> read_exit_file(const std::filesystem::path& path) {
  const auto text = read_attempt_file(path, 0, 64);
  static const std::regex record("(exit|signal) ([0-9]{1,3})\n");
  std::smatch match;
  if (!text || !std::regex_match(*text, match, record)) return std::nullopt;
  const int value = std::stoi(match[2]);
  ExitStatus status;
  if (match[1] == "exit" && value <= 255)
    status.exit_code = value;
  else if (match[1] == "signal" && value >= 1 && value <= 64)
    status.signal = value;
  else
    return std::nullopt;
  return status;
}

}  // namespace fsidoe::executors
