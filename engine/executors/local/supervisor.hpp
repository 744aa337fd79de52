// The supervisor of one attempt: a small process, in a session of its own, that starts the solver with its
// output in the point directory, passes SIGTERM on to it, waits for it and records how it ended. It is
// what lets a solver outlive a kill -9 of fsidoe, and a restarted fsidoe find out what happened.
#pragma once

#include <string>
#include <vector>

namespace fsidoe::executors {

// The argument that makes `fsidoe` act as a supervisor: fsidoe __supervise OUT ERR PIDFILE EXITFILE NICE --
// CMD... (NICE: the solver's niceness, 0-19)
inline constexpr const char* kSuperviseArgument = "__supervise";

// The supervisor's whole life; argv as after kSuperviseArgument. Returns the supervisor's exit code.
int supervise(const std::vector<std::string>& arguments);

}  // namespace fsidoe::executors
