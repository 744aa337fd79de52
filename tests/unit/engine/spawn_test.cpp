// The one way fsidoe starts processes: what the child gets (mask, signal actions, session, descriptors),
// in both modes (a child of ours, and a detached one that is nobody's child here), and what a failure says.
#include "engine/process/spawn.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

namespace fsidoe::process {
namespace {

namespace fs = std::filesystem;

std::string read_text(const fs::path& path) {
  std::ostringstream text;
  text << std::ifstream(path).rdbuf();
  return text.str();
}

class SpawnTest : public ::testing::TestWithParam<bool> {
 protected:
  void SetUp() override {
    directory = fs::path(testing::TempDir()) / ("spawn-" + std::to_string(::getpid()));
    fs::remove_all(directory);
    fs::create_directories(directory);
  }
  void TearDown() override { fs::remove_all(directory); }

  bool detached() const { return GetParam(); }

  // Runs `argv` with its stdout in a file and returns that file's text once the program has ended: a
  // child of ours is waited for, a detached one is known to have ended by `done_marker` in its output.
  std::string output_of(std::vector<std::string> argv, bool new_session = false) {
    const auto out = directory / "out";
    fs::remove(out);
    SpawnOptions options;
    options.argv = std::move(argv);
    options.redirects = {Redirect::file(1, out, O_WRONLY | O_CREAT | O_TRUNC)};
    options.new_session = new_session;
    options.detached = detached();
    const pid_t pid = spawn(options);
    if (!detached()) {
      const int status = wait_for(pid);
      EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << status;
      return read_text(out);
    }
    for (int i = 0; i < 500; ++i) {
      const auto text = read_text(out);
      if (text.find("end\n") != std::string::npos) return text;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    ADD_FAILURE() << "the detached child did not finish";
    return read_text(out);
  }

  fs::path directory;
};

// glibc's posix_spawn leaves its two internal signals (32 and 33, below SIGRTMIN: no program on glibc
// can use them) ignored in the child, whatever it is asked: the SigIgn line without them.
std::string without_glibcs_own_signals(std::string status) {
  const std::string key = "SigIgn:\t";
  const auto at = status.find(key);
  if (at == std::string::npos) return status;
  const auto start = at + key.size();
  const auto ignored = std::stoull(status.substr(start, 16), nullptr, 16) & ~((1ull << 31) | (1ull << 32));
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", ignored);
  return status.replace(start, 16, hex);
}

// The parent's thread blocks and ignores signals (as fsidoe's do: SIGCHLD blocked by the local executor,
// SIGINT and SIGTERM under `fsidoe serve`): the child has none of it.
TEST_P(SpawnTest, TheChildStartsWithAnEmptySignalMaskAndDefaultActions) {
  sigset_t blocked, previous;
  sigemptyset(&blocked);
  sigaddset(&blocked, SIGCHLD);
  sigaddset(&blocked, SIGUSR1);
  sigaddset(&blocked, SIGTERM);
  ASSERT_EQ(pthread_sigmask(SIG_BLOCK, &blocked, &previous), 0);
  const auto ignored_before = std::signal(SIGUSR2, SIG_IGN);
  const auto status = output_of({"/bin/sh", "-c", "grep -E '^Sig(Blk|Ign)' /proc/self/status; echo end"});
  std::signal(SIGUSR2, ignored_before);
  pthread_sigmask(SIG_SETMASK, &previous, nullptr);
  EXPECT_EQ(without_glibcs_own_signals(status),
            "SigBlk:\t0000000000000000\nSigIgn:\t0000000000000000\nend\n");
}

// Session and parent from /proc/PID/stat: "PID (COMM) STATE PPID PGRP SESSION ...".
struct Stat {
  long pid = 0, parent = 0, group = 0, session = 0;
};
Stat parse_stat(const std::string& text) {
  Stat s;
  std::istringstream head(text.substr(0, text.find(' ')));
  head >> s.pid;
  std::istringstream fields(text.substr(text.rfind(')') + 2));
  char state = 0;
  fields >> state >> s.parent >> s.group >> s.session;
  return s;
}

TEST_P(SpawnTest, ANewSessionIsTheChildsOwnOtherwiseItKeepsOurs) {
  const auto own = parse_stat(output_of({"/bin/sh", "-c", "cat /proc/$$/stat; echo; echo end"}, true));
  EXPECT_EQ(own.session, own.group);
  EXPECT_NE(own.session, ::getsid(0));
  if (detached()) {
    // Nobody's child here: the middle process that made the session has exited.
    EXPECT_NE(own.parent, ::getpid());
    EXPECT_NE(own.session, own.pid);  // a session's member, not its leader: it can take no terminal
  } else {
    EXPECT_EQ(own.session, own.pid);
    EXPECT_EQ(own.parent, ::getpid());
    const auto kept = parse_stat(output_of({"/bin/sh", "-c", "cat /proc/$$/stat; echo; echo end"}, false));
    EXPECT_EQ(kept.session, ::getsid(0));
  }
}

TEST_P(SpawnTest, RedirectionsFromFilesAndDescriptorsAndNothingElseLeaks) {
  { std::ofstream(directory / "in") << "hello\n"; }
  { std::ofstream(directory / "log") << "before\n"; }
  int pipe_ends[2];
  ASSERT_EQ(::pipe(pipe_ends), 0);
  const int leak = ::open("/dev/null", O_RDONLY);  // not close-on-exec: the helper closes it anyway
  ASSERT_GE(leak, 3);
  SpawnOptions options;
  options.argv = {"/bin/sh", "-c",
                  "cat; echo to-stderr >&2; test -e /proc/$$/fd/" + std::to_string(leak) +
                      " && echo leaked || echo closed"};
  options.redirects = {Redirect::file(0, directory / "in", O_RDONLY),
                       Redirect::file(1, directory / "log", O_WRONLY | O_APPEND),
                       Redirect::descriptor(2, pipe_ends[1])};
  options.detached = detached();
  const pid_t pid = spawn(options);
  ::close(pipe_ends[1]);
  ::close(leak);
  std::string err;
  char buffer[256];
  for (ssize_t n; (n = ::read(pipe_ends[0], buffer, sizeof buffer)) > 0;) err.append(buffer, n);
  ::close(pipe_ends[0]);
  if (!detached()) wait_for(pid);
  EXPECT_EQ(err, "to-stderr\n");  // end of file: the pipe's write end closed in the child too
  EXPECT_EQ(read_text(directory / "log"), "before\nhello\nclosed\n");
}

TEST_P(SpawnTest, AProgramThatCannotBeExecutedIsAnErrorNamingItAndWhy) {
  for (const std::string program : {"/nonexistent/program", "no-such-program-on-the-path"}) {
    SpawnOptions options;
    options.argv = {program, "argument"};
    options.detached = detached();
    try {
      spawn(options);
      ADD_FAILURE() << program;
    } catch (const SpawnError& e) {
      EXPECT_EQ(std::string(e.what()), "cannot execute " + program + ": No such file or directory");
    }
  }
  const auto script = directory / "not-executable";
  { std::ofstream(script) << "#!/bin/sh\n"; }
  SpawnOptions options;
  options.argv = {script.string()};
  options.detached = detached();
  try {
    spawn(options);
    ADD_FAILURE();
  } catch (const SpawnError& e) {
    EXPECT_EQ(std::string(e.what()), "cannot execute " + script.string() + ": Permission denied");
  }
  options.argv = {"/bin/true"};
  options.redirects = {Redirect::file(1, directory / "missing" / "out", O_WRONLY | O_CREAT)};
  try {
    spawn(options);
    ADD_FAILURE();
  } catch (const SpawnError& e) {
    EXPECT_EQ(std::string(e.what()),
              "cannot open " + (directory / "missing" / "out").string() + ": No such file or directory");
  }
}

TEST_P(SpawnTest, TheEnvironmentIsThisProcesssUnlessOneIsGiven) {
  ::setenv("FSIDOE_SPAWN_TEST", "inherited", 1);
  EXPECT_EQ(output_of({"/bin/sh", "-c", "echo $FSIDOE_SPAWN_TEST; echo end"}), "inherited\nend\n");
  const auto out = directory / "env";
  SpawnOptions options;
  options.argv = {"/bin/sh", "-c", "echo ${FSIDOE_SPAWN_TEST:-unset} $ONLY; echo end"};
  options.environment = std::vector<std::string>{"ONLY=given"};
  options.redirects = {Redirect::file(1, out, O_WRONLY | O_CREAT | O_TRUNC)};
  options.detached = detached();
  const pid_t pid = spawn(options);
  if (!detached()) wait_for(pid);
  for (int i = 0; i < 500 && read_text(out).find("end\n") == std::string::npos; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  EXPECT_EQ(read_text(out), "unset given\nend\n");
  ::unsetenv("FSIDOE_SPAWN_TEST");
}

TEST(Spawn, ADetachedChildIsNotOurs) {
  SpawnOptions options;
  options.argv = {"sleep", "30"};
  options.detached = true;
  const pid_t pid = spawn(options);
  int status = 0;
  EXPECT_EQ(::waitpid(pid, &status, WNOHANG), -1);
  EXPECT_EQ(errno, ECHILD);
  EXPECT_EQ(::kill(pid, 0), 0);  // it runs
  ::kill(pid, SIGKILL);
}

INSTANTIATE_TEST_SUITE_P(ChildOrDetached, SpawnTest, ::testing::Bool(),
                         [](const ::testing::TestParamInfo<bool>& info) {
                           return info.param ? "Detached" : "Child";
                         });

}  // namespace
}  // namespace fsidoe::process
