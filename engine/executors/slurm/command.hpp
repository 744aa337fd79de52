// Runs one short command (sbatch, squeue, scancel) to its end with its output captured, and a time limit:
// a batch controller that does not answer must not hang fsidoe.
#pragma once

#include <string>
#include <vector>

namespace fsidoe::executors {

struct CommandResult {
  bool started = false;    // false: the program could not be executed at all (why in `err`)
  bool timed_out = false;  // killed after the time limit
  int exit_code = -1;      // 128 + signal when a signal ended it
  std::string out, err;

  bool ok() const { return started && !timed_out && exit_code == 0; }
  // What went wrong, for messages: the first line of stderr, or how it ended.
  std::string problem() const;
};

// argv[0] is looked up on PATH. Stdin is /dev/null.
CommandResult run_command(const std::vector<std::string>& argv, double timeout_s);

}  // namespace fsidoe::executors
