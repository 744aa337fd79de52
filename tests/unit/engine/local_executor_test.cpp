// The local executor's supervisor, through the real fsidoe executable: what the solver it starts inherits.
#include "engine/executors/local/local_executor.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

using namespace fsidoe::executors;
namespace fs = std::filesystem;

namespace {

// Launches `command` under a supervisor and returns its standard output once it has ended.
std::string run_supervised(int nice, const std::vector<std::string>& command) {
  const fs::path directory =
      fs::path(testing::TempDir()) / ("local-" + std::to_string(::getpid()) + "-" + std::to_string(nice));
  fs::remove_all(directory);
  fs::create_directories(directory);
  LocalExecutor executor(FSIDOE_EXECUTABLE, nice);
  LaunchSpec spec;
  spec.files = {directory, 1};
  spec.job_name = "nice-test";
  spec.command = command;
  const Job job = executor.launch(spec);
  bool gone = false;
  std::optional<ExitStatus> status;
  for (int i = 0; i < 500 && !(status = executor.poll(job, gone)) && !gone; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  EXPECT_TRUE(status) << "the supervised command did not end";
  std::ostringstream out;
  out << std::ifstream(spec.files.out()).rdbuf();
  fs::remove_all(directory);
  return out.str();
}

}  // namespace

TEST(LocalExecutor, TheSolverRunsAtTheCampaignsNiceness) {
  // `nice` prints its own niceness; the autogroup line is there where the kernel has autogroups.
  const std::string script = "nice; cat /proc/self/autogroup 2>/dev/null || echo none";
  const auto niced = run_supervised(12, {"/bin/sh", "-c", script});
  EXPECT_EQ(niced.substr(0, 3), "12\n") << niced;
  if (niced.find("none") == std::string::npos) {
    EXPECT_NE(niced.find(" nice 12"), std::string::npos) << niced;
  }
  const auto plain = run_supervised(0, {"/bin/sh", "-c", script});
  EXPECT_EQ(plain.substr(0, 2), "0\n") << plain;
}

TEST(LocalExecutor, TheSolverStartsWithAnEmptySignalMaskThoughFsidoeBlocksSigchld) {
  // The executor blocks SIGCHLD in this thread (to wait for supervisors with sigtimedwait). Of the ignored
  // signals only glibc's own two remain (32 and 33: its posix_spawn leaves them so, see spawn_test.cpp).
  // And fsidoe may have been started ignoring signals (nohup: SIGHUP): the solver must not inherit that.
  const auto hangup = std::signal(SIGHUP, SIG_IGN);
  const auto status = run_supervised(0, {"/bin/sh", "-c", "grep -E '^Sig(Blk|Ign)' /proc/self/status"});
  std::signal(SIGHUP, hangup);
  EXPECT_EQ(status, "SigBlk:\t0000000000000000\nSigIgn:\t0000000180000000\n");
}

TEST(LocalExecutor, ASolverThatCannotBeExecutedEndsItsAttemptWithExit127AndWhy) {
  const fs::path directory = fs::path(testing::TempDir()) / ("local-missing-" + std::to_string(::getpid()));
  fs::remove_all(directory);
  fs::create_directories(directory);
  LocalExecutor executor(FSIDOE_EXECUTABLE, 0);
  LaunchSpec spec;
  spec.files = {directory, 1};
  spec.job_name = "missing-test";
  spec.command = {(directory / "no-such-solver").string(), "point.json"};
  const Job job = executor.launch(spec);
  bool gone = false;
  std::optional<ExitStatus> status;
  for (int i = 0; i < 500 && !(status = executor.poll(job, gone)) && !gone; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_TRUE(status);
  EXPECT_FALSE(gone);
  EXPECT_EQ(status->exit_code, 127);
  std::ostringstream err;
  err << std::ifstream(spec.files.err()).rdbuf();
  EXPECT_EQ(err.str(), "fsidoe: cannot execute " + (directory / "no-such-solver").string() +
                           ": No such file or directory\n");
  fs::remove_all(directory);
}
