// Harness for the engine's integration tests: runs the real `fsidoe` binary as a child process against
// fsidoe-fault-solver, each test in its own temporary directory, and reads the store back read-only.
#pragma once

#include <gtest/gtest.h>
#include <sys/types.h>

#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace fsidoe::it {

namespace fs = std::filesystem;
using nlohmann::json;

// Polls `condition` every few milliseconds until it holds or `timeout_s` passes; returns whether it held.
bool eventually(const std::function<bool()>& condition, double timeout_s);

std::string read_text(const fs::path& path);

// The time at the start of each log line of `run` and `serve` ("2025-01-31T12:34:56.789Z ") taken away,
// lines without one kept as they are: what a test compares.
std::string untimed(const std::string& text);

// Whether `pid` is alive (not a zombie) and is still the process that started at `start_time`
// (clock ticks since boot, /proc/PID/stat field 22): guards against a reused pid.
bool alive(pid_t pid, unsigned long long start_time);
std::optional<unsigned long long> start_time(pid_t pid);

// A child process with stdout and stderr in files. The destructor SIGKILLs and reaps it if it still runs.
class Process {
 public:
  Process(const std::vector<std::string>& argv, const fs::path& cwd, const std::vector<std::string>& env,
          const fs::path& out, const fs::path& err);
  ~Process();
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;

  pid_t pid() const { return pid_; }
  // The exit code (128 + signal when killed), or nothing if it still runs after `timeout_s`.
  std::optional<int> wait(double timeout_s);
  void kill9();  // SIGKILL and reap: the crash the engine must survive
  std::string out() const { return read_text(out_); }
  std::string err() const { return read_text(err_); }

 private:
  pid_t pid_ = -1;
  std::optional<int> exit_code_;
  fs::path out_, err_;
};

struct Output {
  int code = -1;
  std::string out, err;
};

// One HTTP exchange with a server on this machine.
struct HttpReply {
  int status = 0;
  std::string body;
};
// GET `path` from ADDRESS:PORT (sent as the Host too); nothing when no server accepts the connection or
// the whole answer has not come within `timeout_s`.
std::optional<HttpReply> http_get(const std::string& address, int port, const std::string& path,
                                  double timeout_s = 5);

// A TCP port in use: a socket listening on 127.0.0.1:PORT for as long as the object lives.
class HeldPort {
 public:
  explicit HeldPort(int port = 0);  // 0: any free port
  ~HeldPort();
  HeldPort(const HeldPort&) = delete;
  HeldPort& operator=(const HeldPort&) = delete;

  bool held() const { return fd_ >= 0; }  // false when the port was taken already
  int port() const { return port_; }

 private:
  int fd_ = -1;
  int port_ = 0;
};

// One row per result row, columns as text (NULL as "NULL").
using Rows = std::vector<std::vector<std::string>>;

// One line of DIR/launches.log as the fault solver writes it.
struct Launch {
  pid_t pid = 0;
  unsigned long long start_time = 0;
  int number = 0;
  std::string action;
};

// What a test expects of one attempt row.
struct ExpectedAttempt {
  std::string outcome;
  std::string exit_code;  // as text, "NULL" when there is none
  std::string message;
  std::string stderr_contains = "";
};

class EngineTest : public ::testing::Test {
 protected:
  void SetUp() override;
  void TearDown() override;

  // The minimal valid campaign of 10 training + 2 test points, patched with `patch` (JSON merge patch).
  static json campaign(const json& patch = json::object());
  void write_campaign(const json& campaign);
  void write_plan(const json& plan);  // the fault solver's plan (FSIDOE_FAULT_PLAN)

  // `fsidoe run` on the campaign file, store and fault solver of this test, in the background, with
  // `serve_options` (by default --no-serve; {} serves on the default port and address); `global`: options
  // before the command (--umask).
  std::unique_ptr<Process> start_run(const std::vector<std::string>& serve_options = {"--no-serve"},
                                     const std::vector<std::string>& global = {});
  // Any fsidoe command line run to its end (fails the test if it takes longer than `timeout_s`).
  Output fsidoe(const std::vector<std::string>& args, double timeout_s = 60);
  Output run(double timeout_s = 60);  // `fsidoe run` to its end

  fs::path runs_dir() const { return db_.parent_path() / "runs" / "t"; }  // beside the store
  fs::path point_dir(const std::string& label) const { return runs_dir() / label; }
  std::vector<Launch> launches(const std::string& label) const;
  int launch_count(const std::string& label) const { return static_cast<int>(launches(label).size()); }
  // Creates the file the plan's "wait_for" names, letting held solvers finish.
  void release(const std::string& name = "release") const;

  // Read-only queries on the store, each on a fresh connection (as a second process would).
  Rows query(const std::string& sql) const;
  std::string scalar(const std::string& sql) const;
  // The first value, or nothing when the query fails (the store or its tables not there yet): for polling.
  std::optional<std::string> try_scalar(const std::string& sql) const;
  // Progress events stored for a point: a runner following its solver adds them.
  int progress_events(const std::string& label) const;
  std::string point_state(const std::string& label) const;
  std::map<std::string, std::string> point_states() const;
  void expect_attempts(const std::string& label, const std::vector<ExpectedAttempt>& expected) const;
  // Every result row carries the fault solver's objectives for its point's parameters.
  void expect_results_match_parameters() const;
  // Every solver any test run started has ended.
  void expect_no_solver_alive() const;
  // How many solvers any test run started are still alive (for waiting on a stop that takes its time).
  int solvers_alive() const;
  // The recovery invariants: every point done with exactly one launch and one result, store intact.
  void expect_complete_with_single_launches() const;

  // SIGKILLs the process group of every supervisor still alive (they run in their own sessions).
  void stop_solvers() const;

  fs::path dir_, db_, campaign_file_, plan_;
  static constexpr int kPoints = 12;
};

std::string label(int index);  // 1 -> "p0001"

}  // namespace fsidoe::it
