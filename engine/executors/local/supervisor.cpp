#include "engine/executors/local/supervisor.hpp"

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <optional>
#include <system_error>

#include "engine/executors/local/local_executor.hpp"
#include "engine/process/spawn.hpp"
#include "solver/io/atomic_file.hpp"

namespace fsidoe::executors {
namespace {

// The solver's pid for the signal handler, which forwards SIGTERM and SIGINT to it.
volatile sig_atomic_t solver_pid = 0;
volatile sig_atomic_t stop_requested = 0;

extern "C" void forward_signal(int signal) {
  stop_requested = 1;
  if (solver_pid > 0) ::kill(solver_pid, signal);
}

// Writes one of the attempt's records; on failure says why on stderr (the attempt's .err) and returns the
// supervisor's exit code for it: kNoSpaceExitCode when the device is full, which the executor reports.
std::optional<int> write_record(const std::string& path, const std::string& text) {
  try {
    io::write_atomically(path, text);
    return std::nullopt;
  } catch (const std::system_error& e) {
    std::fprintf(stderr, "fsidoe supervisor: %s\n", e.what());
    return io::is_no_space(e.code()) ? kNoSpaceExitCode : 1;
  }
}

std::optional<int> niceness(const std::string& text) {
  if (text.empty() || text.size() > 2 || text.find_first_not_of("0123456789") != std::string::npos)
    return std::nullopt;
  const int n = std::stoi(text);
  return n <= 19 ? std::optional<int>(n) : std::nullopt;
}

// The supervisor leads a session of its own, which the kernel schedules as one group (autogroup) against
// fsidoe's: the process's niceness alone would only rank it within that group, so the group's is set too
// (where the kernel has autogroups). The solver inherits both.
void lower_priority(int nice) {
  if (nice == 0) return;
  ::setpriority(PRIO_PROCESS, 0, nice);
  if (std::FILE* group = std::fopen("/proc/self/autogroup", "w")) {
    std::fprintf(group, "%d", nice);
    std::fclose(group);
  }
}

}  // namespace

int supervise(const std::vector<std::string>& arguments) {
  if (arguments.size() < 7 || arguments[5] != "--" || !niceness(arguments[4])) {
    std::cerr << "usage: fsidoe " << kSuperviseArgument << " OUT ERR PIDFILE EXITFILE NICE -- COMMAND...\n";
    return 2;
  }
  const std::string& out = arguments[0];
  const std::string& err = arguments[1];
  const std::string& pid_file = arguments[2];
  const std::string& exit_file = arguments[3];
  // Nothing of fsidoe's stays open here: not the store, not the run lock a restarted fsidoe must take.
  ::close_range(3, ~0U, 0);
  lower_priority(*niceness(arguments[4]));

  struct sigaction action {};
  action.sa_handler = forward_signal;
  sigemptyset(&action.sa_mask);
  ::sigaction(SIGTERM, &action, nullptr);
  ::sigaction(SIGINT, &action, nullptr);
  // Without its pid file no restarted fsidoe could adopt the solver: then it is not started at all.
  if (const auto failed =
          write_record(pid_file, std::to_string(::getpid()) + " " +
                                     std::to_string(process_start_time(::getpid()).value_or(0)) + "\n"))
    return *failed;

  // The solver stays in this session (the session is the job: what terminate and kill reach); its exec
  // failing is its attempt's ending (exit 127, as a shell reports it), told in its stderr file.
  process::SpawnOptions solver;
  solver.argv.assign(arguments.begin() + 6, arguments.end());
  solver.redirects = {process::Redirect::file(1, out, O_WRONLY | O_CREAT | O_APPEND),
                      process::Redirect::file(2, err, O_WRONLY | O_CREAT | O_APPEND)};
  pid_t child = 0;
  try {
    child = process::spawn(solver);
  } catch (const process::SpawnError& e) {
    if (std::FILE* log = std::fopen(err.c_str(), "a")) {
      std::fprintf(log, "fsidoe: %s\n", e.what());
      std::fclose(log);
    }
    return write_record(exit_file, "exit 127\n").value_or(0);
  }
  // A SIGTERM that came while the solver was being started found no pid to forward to.
  solver_pid = child;
  if (stop_requested) ::kill(child, SIGTERM);

  const int status = process::wait_for(child);
  solver_pid = 0;  // reaped: its pid may be reused, a late SIGTERM must not reach that process
  return write_record(exit_file, WIFEXITED(status) ? "exit " + std::to_string(WEXITSTATUS(status)) + "\n"
                                                   : "signal " + std::to_string(WTERMSIG(status)) + "\n")
      .value_or(0);
}

}  // namespace fsidoe::executors
