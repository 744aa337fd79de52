// Starting a child process: the one way fsidoe does it (the local executor's supervisor, the supervisor's
// solver, Slurm's commands, the solver-settings check, the server's runners). Whatever the caller's
// threads block or ignore, the child starts as if from a shell: an empty signal mask, every signal's
// default action, and no descriptor but 0, 1 and 2.
#pragma once

#include <sys/types.h>

#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace fsidoe::process {

// One of the child's standard descriptors (0, 1 or 2): a file opened here with `flags` (created 0644), or
// a descriptor of this process (a pipe's end); one not named is inherited.
struct Redirect {
  int target = 0;
  std::filesystem::path path;
  int flags = 0;
  int source = -1;

  static Redirect file(int target, std::filesystem::path path, int flags);
  static Redirect descriptor(int target, int source);
};

struct SpawnOptions {
  std::vector<std::string> argv;                        // argv[0]: a path, or a name looked up on PATH
  std::optional<std::vector<std::string>> environment;  // NAME=VALUE each; nothing: this process's
  std::vector<Redirect> redirects;
  bool new_session = false;  // the child leads a session (and process group) of its own
  // The child is not this process's child but init's (or a subreaper's), in a session of its own: it
  // outlives this process and never becomes its zombie. Between the forks only async-signal-safe calls.
  bool detached = false;
};

// What could not be started, with the reason: "cannot execute PROGRAM: No such file or directory",
// "cannot open PATH: Permission denied".
class SpawnError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Starts the process and returns its pid; throws SpawnError when it could not be started (an exec that
// failed included).
pid_t spawn(const SpawnOptions& options);

// Waits for a child to end (retrying after signals) and returns its waitpid status.
int wait_for(pid_t pid);

}  // namespace fsidoe::process
