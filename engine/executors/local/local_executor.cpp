#include "engine/executors/local/local_executor.hpp"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "engine/executors/local/supervisor.hpp"
#include "engine/process/spawn.hpp"

extern char** environ;

namespace fsidoe::executors {
namespace {

std::optional<std::pair<std::int64_t, unsigned long long>> read_pid_file(const std::filesystem::path& path) {
  std::istringstream in(read_attempt_file(path, 0, 64).value_or(""));
  std::int64_t pid = 0;
  unsigned long long start = 0;
  if (!(in >> pid >> start) || pid <= 0) return std::nullopt;
  return std::pair{pid, start};
}

// Whether `pid` is the live supervisor of this attempt: its command line names the attempt's pid file.
// The pid file sits where the solver writes too, so its pid alone could name any process: adopting that
// one would have its whole session signalled at the attempt's timeout.
bool is_supervisor_of(std::int64_t pid, const AttemptFiles& files) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/cmdline", std::ios::binary);
  std::vector<std::string> argv;
  for (std::string word; std::getline(in, word, '\0');) argv.push_back(word);
  if (argv.size() <= 4 || argv[1] != kSuperviseArgument) return false;
  std::error_code error;  // the same file under another spelling of its path counts too
  return argv[4] == files.pid().string() || std::filesystem::equivalent(argv[4], files.pid(), error);
}

// The live supervisor of an attempt: the one its pid file names, or else one found by its command line
// (the pid file may be unreadable or rewritten).
std::optional<std::int64_t> live_supervisor(const AttemptFiles& files) {
  if (const auto pid = read_pid_file(files.pid());
      pid && process_start_time(pid->first) == pid->second && is_supervisor_of(pid->first, files))
    return pid->first;
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator("/proc", error)) {
    const std::string name = entry.path().filename();
    if (name.empty() || name.find_first_not_of("0123456789") != std::string::npos) continue;
    const std::int64_t pid = std::stoll(name);
    if (is_supervisor_of(pid, files) && process_start_time(pid)) return pid;
  }
  return std::nullopt;
}

struct ProcessEntry {
  pid_t pid, parent;
};

// Every live process of session `sid`. The supervisor starts a session, and launchers such as mpirun give
// their ranks process groups of their own but keep them in it: the session is the job.
std::vector<ProcessEntry> session_members(pid_t sid) {
  std::vector<ProcessEntry> members;
  if (sid <= 0) return members;  // no job (0 would be the kernel's threads, or a container's outside)
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator("/proc", error)) {
    const std::string name = entry.path().filename();
    if (name.empty() || name.find_first_not_of("0123456789") != std::string::npos) continue;
    const auto pid = static_cast<pid_t>(std::stol(name));
    if (const auto stat = process_stat(pid); stat && stat->session == sid)
      members.push_back({pid, static_cast<pid_t>(stat->parent)});
  }
  return members;
}

}  // namespace

std::optional<ProcessStat> process_stat(std::int64_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string stat((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto close = stat.rfind(')');  // the command name, in parentheses, may hold spaces
  if (close == std::string::npos) return std::nullopt;
  std::istringstream fields(stat.substr(close + 2));
  char state = 0;
  ProcessStat result;
  long group = 0;
  fields >> state >> result.parent >> group >> result.session;
  if (state == 'Z' || state == 'X') return std::nullopt;  // exited, not yet reaped
  std::string skipped;
  for (int field = 7; field < 22; ++field) fields >> skipped;
  if (!(fields >> result.start_time)) return std::nullopt;
  return result;
}

std::optional<unsigned long long> process_start_time(std::int64_t pid) {
  const auto stat = process_stat(pid);
  if (!stat) return std::nullopt;
  return stat->start_time;
}

LocalExecutor::LocalExecutor(std::filesystem::path supervisor, int nice)
    : supervisor_(std::move(supervisor)), nice_(nice) {
  sigemptyset(&sigchld_);
  sigaddset(&sigchld_, SIGCHLD);
  pthread_sigmask(SIG_BLOCK, &sigchld_, nullptr);
}

std::string LocalExecutor::host() const {
  char name[256] = {};
  gethostname(name, sizeof name - 1);
  return name;
}

Job LocalExecutor::launch(const LaunchSpec& spec) {
  if (spec.command.empty()) throw std::invalid_argument("empty solver command");
  const auto& f = spec.files;
  std::vector<std::string> arguments = {
      supervisor_.string(), kSuperviseArgument, f.out().string(),      f.err().string(),
      f.pid().string(),     f.exit().string(),  std::to_string(nice_), "--"};
  arguments.insert(arguments.end(), spec.command.begin(), spec.command.end());
  // OpenMPI refuses root without these; ob1 halves mpirun's start-up here (docs/architecture.md).
  std::vector<std::string> environment;
  for (char** e = environ; *e; ++e) environment.emplace_back(*e);
  for (const std::string d :
       {"OMPI_ALLOW_RUN_AS_ROOT=1", "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1", "OMPI_MCA_pml=ob1"}) {
    const auto key = d.substr(0, d.find('=') + 1);
    if (std::none_of(environment.begin(), environment.end(),
                     [&](const std::string& e) { return e.rfind(key, 0) == 0; }))
      environment.push_back(d);
  }
  std::error_code ignored;
  std::filesystem::remove(f.exit(), ignored);

  // The supervisor gets a session of its own and /dev/null for its input.
  process::SpawnOptions options;
  options.argv = std::move(arguments);
  options.environment = std::move(environment);
  options.new_session = true;
  options.redirects = {process::Redirect::file(0, "/dev/null", O_RDONLY),
                       process::Redirect::file(1, "/dev/null", O_WRONLY),
                       process::Redirect::file(2, f.err(), O_WRONLY | O_CREAT | O_APPEND)};
  pid_t pid = 0;
  try {
    pid = process::spawn(options);
  } catch (const process::SpawnError& e) {
    throw std::runtime_error("cannot start the supervisor: " + std::string(e.what()));
  }
  return Job{f, pid, ""};
}

bool LocalExecutor::was_started(const AttemptFiles& files) const {
  return std::filesystem::exists(files.pid()) || std::filesystem::exists(files.exit());
}

std::optional<Job> LocalExecutor::adopt(const AttemptFiles& files) {
  if (const auto supervisor = live_supervisor(files)) return Job{files, *supervisor, ""};
  // Ended while no fsidoe looked: poll reads its record.
  if (read_exit_file(files.exit())) return Job{files, 0, ""};
  return std::nullopt;
}

std::optional<ExitStatus> LocalExecutor::poll(const Job& job, bool& gone) {
  gone = false;
  if (auto status = read_exit_file(job.files.exit())) {
    int ignored = 0;
    if (job.process > 0) ::waitpid(static_cast<pid_t>(job.process), &ignored, WNOHANG);  // reap our child
    return status;
  }
  int status = 0;
  bool alive = false, ours = false;
  if (job.process > 0) {
    const pid_t reaped = ::waitpid(static_cast<pid_t>(job.process), &status, WNOHANG);
    alive = reaped == 0;
    ours = reaped > 0;
    if (reaped < 0 && errno == ECHILD)  // adopted after a restart: not our child
      alive = is_supervisor_of(job.process, job.files) && process_start_time(job.process).has_value();
  }
  if (alive) return std::nullopt;
  if (auto late = read_exit_file(job.files.exit())) return late;
  gone = true;
  ExitStatus ending;
  if (ours && WIFSIGNALED(status)) ending.signal = WTERMSIG(status);
  // The supervisor could not write the pid file or the exit record: the device is full.
  if (ours && WIFEXITED(status) && WEXITSTATUS(status) == kNoSpaceExitCode) ending.no_space = true;
  return ending;
}

void LocalExecutor::terminate(const Job& job) {
  if (read_exit_file(job.files.exit())) return;  // already ended: its pid may be reused by now
  // SIGTERM goes to the processes doing the work, the leaves of the job's tree: under mpirun the ranks
  // checkpoint and exit 4 and mpirun passes that on, whereas a SIGTERM to mpirun itself ends with 1.
  const auto supervisor = static_cast<pid_t>(job.process);
  const auto members = session_members(supervisor);
  std::vector<pid_t> leaves;
  for (const auto& m : members) {
    const bool has_children =
        std::any_of(members.begin(), members.end(), [&](const ProcessEntry& c) { return c.parent == m.pid; });
    if (m.pid != supervisor && !has_children) leaves.push_back(m.pid);
  }
  // The solver has not started yet: the supervisor passes SIGTERM on once it has.
  if (leaves.empty() && !members.empty()) leaves.push_back(supervisor);
  for (pid_t pid : leaves) ::kill(pid, SIGTERM);
}

void LocalExecutor::kill(const Job& job) {
  for (const auto& m : session_members(static_cast<pid_t>(job.process))) ::kill(m.pid, SIGKILL);
}

void LocalExecutor::wait_for_activity(double max_seconds) {
  timespec timeout{};
  timeout.tv_sec = static_cast<time_t>(max_seconds);
  timeout.tv_nsec = static_cast<long>((max_seconds - std::floor(max_seconds)) * 1e9);
  sigtimedwait(&sigchld_, nullptr, &timeout);
}

}  // namespace fsidoe::executors
