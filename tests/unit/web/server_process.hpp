// `fsidoe serve` as a child process, for the tests of its command line and the REST fuzzer: its port read
// from what it prints, its resident memory read from /proc.
#pragma once

#include <sys/types.h>

#include <filesystem>
#include <string>
#include <vector>

namespace fsidoe::test {

class ServerProcess {
 public:
  // Starts FSIDOE_EXECUTABLE (or $FSIDOE_SERVE_EXECUTABLE, another build's) serve `arguments` with stdout and
  // stderr in files of `directory`, and waits
  // (up to 20 s) for its "serving http://..." line; throws std::runtime_error with its output if none comes.
  ServerProcess(const std::vector<std::string>& arguments, const std::filesystem::path& directory);
  ~ServerProcess();  // SIGTERM, then SIGKILL if it has not ended within 5 s
  ServerProcess(const ServerProcess&) = delete;
  ServerProcess& operator=(const ServerProcess&) = delete;

  pid_t pid() const { return pid_; }
  int port() const { return port_; }
  const std::string& url() const { return url_; }
  std::string out() const;
  std::string err() const;
  bool alive();               // still running (reaps it once it has ended)
  long resident_kib() const;  // VmRSS from /proc/PID/status, -1 when unreadable
  long threads() const;       // Threads from /proc/PID/status, -1 when unreadable
  // SIGTERM and wait; the exit code, 128 + signal when killed, or -1 if it did not end within `timeout_s`.
  int stop(double timeout_s = 5);

 private:
  pid_t pid_ = -1;
  int exit_code_ = -1;
  int port_ = 0;
  std::string url_;
  std::filesystem::path out_, err_;
};

}  // namespace fsidoe::test
