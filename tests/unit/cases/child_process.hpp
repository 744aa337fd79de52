// A child process for the tests that run fsi-solve through its executable: stdout on a pipe, stderr in a
// file, its exit code and peak RSS once it has ended.
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

extern char** environ;

namespace fsidoe::testing {

namespace fs = std::filesystem;

struct Finished {
  int exit_code = -1;
  std::string out, err;
  double peak_rss_bytes = 0;  // getrusage's ru_maxrss of the process
};

inline std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A child process with stdout on a pipe and stderr in a file.
class Child {
 public:
  // With `term_blocked`, the child starts with SIGTERM blocked (as a careful parent spawns fsi-solve, so
  // that a stop sent at once waits for its handler).
  Child(const std::vector<std::string>& args, const fs::path& err_file, bool term_blocked = false) {
    int fds[2];
    if (pipe(fds) != 0) throw std::runtime_error("pipe");
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, fds[1], 1);
    posix_spawn_file_actions_addclose(&actions, fds[0]);
    posix_spawn_file_actions_addopen(&actions, 2, err_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    posix_spawnattr_t attributes;
    posix_spawnattr_init(&attributes);
    sigset_t mask;
    sigemptyset(&mask);
    if (term_blocked) sigaddset(&mask, SIGTERM);
    posix_spawnattr_setsigmask(&attributes, &mask);
    posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETSIGMASK);
    const int spawned = posix_spawn(&pid_, argv[0], &actions, &attributes, argv.data(), environ);
    posix_spawnattr_destroy(&attributes);
    posix_spawn_file_actions_destroy(&actions);
    if (spawned != 0) throw std::runtime_error("spawn " + args[0]);
    close(fds[1]);
    out_ = fds[0];
    err_file_ = err_file;
  }

  // Reads stdout up to and including the next newline; false at end of file.
  bool read_line(std::string& line) {
    line.clear();
    char c;
    while (read(out_, &c, 1) == 1) {
      line += c;
      if (c == '\n') return true;
    }
    return false;
  }

  void signal(int sig) { kill(pid_, sig); }

  Finished wait() {
    Finished f;
    std::string line;
    while (read_line(line)) f.out += line;
    close(out_);
    int status = 0;
    rusage usage{};
    wait4(pid_, &status, 0, &usage);
    f.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    f.peak_rss_bytes = 1024.0 * static_cast<double>(usage.ru_maxrss);
    f.err = slurp(err_file_);
    return f;
  }

 private:
  pid_t pid_ = -1;
  int out_ = -1;
  fs::path err_file_;
};

}  // namespace fsidoe::testing
