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
  // O_EXCL: of two servers starting at once, one creates the token and the other reads it.
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
  if (fd < 0) {
    if (errno == EEXIST) return read_token(path);
    throw file_error("cannot create the token file", path);
  }
  unsigned char random[32];
  const int source = ::open("/dev/urandom", O_RDONLY | O_CLOEXEC);
  const bool got =
      source >= 0 && ::read(source, random, sizeof random) == static_cast<ssize_t>(sizeof random);
  if (source >= 0) ::close(source);
  std::string token;
  static const char* hex = "0123456789abcdef";
  for (unsigned char byte : random) {
    token += hex[byte >> 4];
    token += hex[byte & 15];
  }
  const std::string line = token + "\n";
  const bool written = got && ::write(fd, line.data(), line.size()) == static_cast<ssize_t>(line.size());
  ::close(fd);
  if (!written) {
    ::unlink(path.c_str());
    throw std::runtime_error("cannot write a new token to " + path);
  }
  return token;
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
