#include "web/token.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace fsidoe::web {
namespace {

std::runtime_error file_error(const std::string& what, const std::string& path) {
  return std::runtime_error(what + " " + path + ": " + std::strerror(errno));
}

std::string read_token(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW);
  if (fd < 0) throw file_error("cannot read the token file", path);
  struct stat status {};
  if (::fstat(fd, &status) != 0) {
    ::close(fd);
    throw file_error("cannot read the token file", path);
  }
  if ((status.st_mode & 077) != 0) {
    ::close(fd);
    throw std::runtime_error("the token file " + path +
                             " may be read by others; chmod 600 it (or remove it " + "for a new token)");
  }
  char buffer[128];
  const ssize_t n = ::read(fd, buffer, sizeof buffer);
  ::close(fd);
  std::string token(buffer, n > 0 ? static_cast<size_t>(n) : 0);
  while (!token.empty() && (token.back() == '\n' || token.back() == '\r')) token.pop_back();
  if (token.size() < 32) throw std::runtime_error("the token file " + path + " holds no token (remove it)");
  return token;
}

}  // namespace

std::string token_path(const std::string& db) { return db + ".token"; }

std::string load_or_create_token(const std::string& db) {
  const std::string path = token_path(db);
  if (::access(path.c_str(), F_OK) == 0) return read_token(path);
  unsigned char random[32];
  const int source = ::open("/dev/urandom", O_RDONLY | O_CLOEXEC);
  const bool got =
      source >= 0 && ::read(source, random, sizeof random) == static_cast<ssize_t>(sizeof random);
  if (source >= 0) ::close(source);
  if (!got) throw std::runtime_error("cannot read /dev/urandom for a new token to " + path);
  std::string token;
  static const char* hex = "0123456789abcdef";
  for (unsigned char byte : random) {
    token += hex[byte >> 4];
    token += hex[byte & 15];
  }
  // Written whole to a temporary file first and linked into place: the token file never exists empty or
  // half written, so a second server starting at the same moment reads either no file or the whole
  // token. link() fails with EEXIST where another was first: that one's token is everybody's.
  std::string temporary = path + ".XXXXXX";
  const int fd = ::mkostemp(temporary.data(), O_CLOEXEC);  // mode 0600
  if (fd < 0) throw file_error("cannot create the token file", temporary);
  const std::string line = token + "\n";
  const bool written = ::write(fd, line.data(), line.size()) == static_cast<ssize_t>(line.size());
  const int closed = ::close(fd);
  if (!written || closed != 0) {
    const auto error = file_error("cannot write a new token to", temporary);
    ::unlink(temporary.c_str());
    throw error;
  }
  const int linked = ::link(temporary.c_str(), path.c_str());
  const int link_errno = errno;
  ::unlink(temporary.c_str());
  if (linked == 0) return token;
  errno = link_errno;
  if (errno == EEXIST) return read_token(path);
  throw file_error("cannot create the token file", path);
}

bool bearer_matches(const std::string& authorization, const std::string& token) {
  const std::string expected = "Bearer " + token;
  if (authorization.size() != expected.size() || token.empty()) return false;
  // No early exit: the time taken says nothing about how much of a guess was right.
  unsigned char difference = 0;
  for (size_t i = 0; i < expected.size(); ++i)
    difference |= static_cast<unsigned char>(authorization[i] ^ expected[i]);
  return difference == 0;
}

}  // namespace fsidoe::web
