#include "web/runner.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <vector>

#include "engine/scheduler/run_lock.hpp"

extern char** environ;

namespace fsidoe::web {
namespace {

namespace fs = std::filesystem;

struct Descriptor {
  int fd = -1;
  ~Descriptor() {
    if (fd >= 0) ::close(fd);
  }
};

// True when `size` bytes arrived, false at end of file (the writer closed or exec'd first).
bool read_exactly(int fd, void* data, std::size_t size) {
  auto* bytes = static_cast<char*>(data);
  while (size > 0) {
    const ssize_t n = ::read(fd, bytes, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    bytes += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

std::runtime_error failure(const std::string& what, int error) {
  return std::runtime_error("cannot start a runner: " + what + ": " + std::strerror(error));
}

// Forks twice: the middle process opens a session and exits at once, so the runner is nobody's child
// here. Between fork and exec only async-signal-safe calls (the server has threads). The runner's pid,
// or exec's errno, comes back through a close-on-exec pipe: end of file after the pid means exec worked.
std::int64_t spawn_detached(std::vector<std::string> arguments, const fs::path& log) {
  std::vector<char*> argv;
  for (auto& a : arguments) argv.push_back(a.data());
  argv.push_back(nullptr);
  const Descriptor out{::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644)};
  if (out.fd < 0) throw failure(log.string(), errno);
  const Descriptor null{::open("/dev/null", O_RDONLY | O_CLOEXEC)};
  if (null.fd < 0) throw failure("/dev/null", errno);
  int report[2];
  if (::pipe2(report, O_CLOEXEC) != 0) throw failure("pipe", errno);
  const Descriptor read_end{report[0]};
  Descriptor write_end{report[1]};
  sigset_t none;
  sigemptyset(&none);
  const pid_t middle = ::fork();
  if (middle < 0) throw failure("fork", errno);
  if (middle == 0) {
    ::setsid();
    const pid_t runner = ::fork();
    if (runner != 0) {
      const std::int64_t pid = runner;  // -1 when the fork failed
      (void)!::write(write_end.fd, &pid, sizeof pid);
      ::_exit(0);
    }
    ::dup2(null.fd, STDIN_FILENO);
    ::dup2(out.fd, STDOUT_FILENO);
    ::dup2(out.fd, STDERR_FILENO);
    // Nothing else of the server's may leak into the runner: not its listening socket (the port would
    // stay taken), not a campaign lock of the `fsidoe run` it lives in.
    ::close_range(3, ~0U, CLOSE_RANGE_CLOEXEC);
    // A runner as if started from a shell: the server's threads block SIGCHLD (the local executor) and,
    // under `fsidoe serve`, SIGINT and SIGTERM; whoever started the server may have ignored some.
    ::sigprocmask(SIG_SETMASK, &none, nullptr);
    for (int s = 1; s < NSIG; ++s) ::signal(s, SIG_DFL);  // SIGKILL, SIGSTOP: refused, harmlessly
    ::execve(argv[0], argv.data(), environ);
    const int error = errno;
    (void)!::write(write_end.fd, &error, sizeof error);
    ::_exit(127);
  }
  ::close(write_end.fd);
  write_end.fd = -1;
  int status = 0;
  while (::waitpid(middle, &status, 0) < 0 && errno == EINTR) {
  }
  std::int64_t pid = -1;
  if (!read_exactly(read_end.fd, &pid, sizeof pid) || pid < 0) throw failure("fork", EAGAIN);
  if (int error = 0; read_exactly(read_end.fd, &error, sizeof error)) throw failure(arguments[0], error);
  return pid;
}

}  // namespace

fs::path campaign_runs(const std::string& db, const std::string& campaign) {
  return fs::absolute(db).parent_path() / "runs" / campaign;
}

nlohmann::json RunnerStart::to_json() const {
  if (!started) return {{"started", false}, {"reason", reason}};
  return {{"started", true}, {"pid", pid}, {"log", log.string()}};
}

RunnerStart start_runner(const RunnerCommand& command, store::Store& store,
                         const store::CampaignRow& campaign) {
  RunnerStart start;
  if (command.fsidoe.empty()) {
    start.reason = "this server starts no runners";
    return start;
  }
  const auto counts = store.counts(campaign.id);
  if (counts.pending + counts.running == 0) {
    start.reason = "no point is pending or running";
    return start;
  }
  const fs::path runs = campaign_runs(store.path(), campaign.name);
  fs::create_directories(runs);
  {
    // A probe only: released before the runner starts, which takes the lock for itself.
    const scheduler::RunLock probe(runs / ".lock");
    if (!probe.held()) {
      start.reason = "a runner is already running the campaign";
      return start;
    }
  }
  const fs::path spec = runs / "campaign.json";
  {
    std::ofstream out(spec);
    out << campaign.spec.dump(2) << "\n";
    if (!out) throw std::runtime_error("cannot start a runner: cannot write " + spec.string());
  }
  std::vector<std::string> arguments = {
      command.fsidoe, "run", spec.string(), "--db", fs::absolute(store.path()).string(), "--no-serve"};
  if (!command.solver.empty()) arguments.insert(arguments.end(), {"--solver", command.solver});
  start.log = runs / "runner.log";
  start.pid = spawn_detached(arguments, start.log);
  start.started = true;
  return start;
}

}  // namespace fsidoe::web
