#include "executors/local/local_executor.hpp"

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

extern char** environ;

namespace fsidoe::executors {
namespace {

// --- Supervisor side: runs between fork and _exit, so only async-signal-safe calls. ---

volatile sig_atomic_t solver_pid = 0;
volatile sig_atomic_t terminate_requested = 0;

void forward_signal(int signal) {
  terminate_requested = 1;
  if (solver_pid > 0) ::kill(solver_pid, signal);
}

size_t format_unsigned(unsigned long long value, char* out) {
  char digits[24];
  size_t n = 0;
  do digits[n++] = static_cast<char>('0' + value % 10);
  while ((value /= 10) != 0);
  for (size_t i = 0; i < n; ++i) out[i] = digits[n - 1 - i];
  return n;
}

// Writes `text` to `path` through a temporary name and a rename, so readers see all of it or nothing.
void write_atomically(const char* path, const char* tmp_path, const char* text, size_t size) {
  const int fd = ::open(tmp_path, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return;
  for (size_t written = 0; written < size;) {
    const ssize_t n = ::write(fd, text + written, size - written);
    if (n <= 0 && errno != EINTR) break;
    if (n > 0) written += static_cast<size_t>(n);
  }
  ::close(fd);
  ::rename(tmp_path, path);
}

unsigned long long own_start_time() {
  char buffer[1024];
  const int fd = ::open("/proc/self/stat", O_RDONLY | O_CLOEXEC);
  if (fd < 0) return 0;
  const ssize_t n = ::read(fd, buffer, sizeof buffer - 1);
  ::close(fd);
  if (n <= 0) return 0;
  buffer[n] = '\0';
  // Fields after the command name "(...)": state is field 3, starttime field 22.
  const char* p = std::strrchr(buffer, ')');
  if (!p) return 0;
  for (int field = 2; field < 22 && *p; ++p)
    if (*p == ' ') ++field;
  unsigned long long value = 0;
  for (; *p >= '0' && *p <= '9'; ++p) value = value * 10 + static_cast<unsigned>(*p - '0');
  return value;
}

struct PreparedLaunch {
  std::string out, err, pid, pid_tmp, exit, exit_tmp;
  std::vector<std::string> argv_storage, env_storage;
  std::vector<char*> argv, envp;
};

[[noreturn]] void supervise(const PreparedLaunch& p) {
  // Nothing of fsidoe's stays open here: not its terminal, not the store, not the run lock (an flock that
  // a restarted fsidoe must be able to take at once after a kill -9).
  ::close_range(0, ~0U, 0);
  ::setsid();  // its own session and process group: fsidoe's terminal and death do not reach it
  struct sigaction action {};
  action.sa_handler = forward_signal;
  sigemptyset(&action.sa_mask);
  ::sigaction(SIGTERM, &action, nullptr);
  ::sigaction(SIGINT, &action, nullptr);
  sigset_t none;
  sigemptyset(&none);
  ::sigprocmask(SIG_SETMASK, &none, nullptr);

  char text[64];
  size_t n = format_unsigned(static_cast<unsigned long long>(::getpid()), text);
  text[n++] = ' ';
  n += format_unsigned(own_start_time(), text + n);
  text[n++] = '\n';
  write_atomically(p.pid.c_str(), p.pid_tmp.c_str(), text, n);

  const pid_t child = ::fork();
  if (child == 0) {
    const int in = ::open("/dev/null", O_RDONLY);
    const int out = ::open(p.out.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    const int err = ::open(p.err.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    ::dup2(in, 0);
    ::dup2(out, 1);
    ::dup2(err, 2);
    ::close_range(3, ~0U, 0);
    struct sigaction defaults {};
    defaults.sa_handler = SIG_DFL;
    ::sigaction(SIGTERM, &defaults, nullptr);
    ::sigaction(SIGINT, &defaults, nullptr);
    ::execve(p.argv[0], p.argv.data(), p.envp.data());
    const char message[] = "fsidoe: cannot execute the solver\n";
    (void)!::write(2, message, sizeof message - 1);
    ::_exit(127);
  }
  if (child < 0) ::_exit(126);
  solver_pid = child;
  if (terminate_requested) ::kill(child, SIGTERM);

  int status = 0;
  while (::waitpid(child, &status, 0) < 0 && errno == EINTR) {
  }
  n = 0;
  if (WIFEXITED(status)) {
    std::memcpy(text, "exit ", 5);
    n = 5 + format_unsigned(static_cast<unsigned>(WEXITSTATUS(status)), text + 5);
  } else {
    std::memcpy(text, "signal ", 7);
    n = 7 + format_unsigned(static_cast<unsigned>(WTERMSIG(status)), text + 7);
  }
  text[n++] = '\n';
  write_atomically(p.exit.c_str(), p.exit_tmp.c_str(), text, n);
  ::_exit(0);
}

// --- fsidoe side ---

std::optional<ExitStatus> read_exit_file(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::string kind;
  int value = 0;
  if (!(in >> kind >> value)) return std::nullopt;
  ExitStatus status;
  if (kind == "exit")
    status.exit_code = value;
  else
    status.signal = value;
  return status;
}

std::optional<std::pair<std::int64_t, unsigned long long>> read_pid_file(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::int64_t pid = 0;
  unsigned long long start = 0;
  if (!(in >> pid >> start) || pid <= 0) return std::nullopt;
  return std::pair{pid, start};
}

bool same_process_alive(std::int64_t pid, unsigned long long start_time) {
  const auto current = process_start_time(pid);
  return current && *current == start_time;
}

struct ProcessEntry {
  pid_t pid, parent;
};

// Every process of session `sid`. The supervisor starts a session, and launchers such as mpirun give
// their ranks process groups of their own but keep them in it: the session is the job.
std::vector<ProcessEntry> session_members(pid_t sid) {
  std::vector<ProcessEntry> members;
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator("/proc", error)) {
    const std::string name = entry.path().filename();
    if (name.empty() || name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream in(entry.path() / "stat");
    std::string stat((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const auto close = stat.rfind(')');
    if (close == std::string::npos) continue;
    std::istringstream fields(stat.substr(close + 2));
    char state = 0;
    long parent = 0, group = 0, session = 0;
    if (!(fields >> state >> parent >> group >> session) || session != sid || state == 'Z') continue;
    members.push_back({static_cast<pid_t>(std::stol(name)), static_cast<pid_t>(parent)});
  }
  return members;
}

// An executable named without a directory, found on PATH (execve does not search).
std::string resolve_executable(const std::string& name) {
  if (name.find('/') != std::string::npos) return name;
  const char* path = std::getenv("PATH");
  std::istringstream directories(path ? path : "/usr/local/bin:/usr/bin:/bin");
  for (std::string directory; std::getline(directories, directory, ':');) {
    const auto candidate = std::filesystem::path(directory.empty() ? "." : directory) / name;
    if (::access(candidate.c_str(), X_OK) == 0) return candidate.string();
  }
  return name;
}

}  // namespace

std::optional<unsigned long long> process_start_time(std::int64_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string stat((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto close = stat.rfind(')');
  if (close == std::string::npos) return std::nullopt;
  std::istringstream fields(stat.substr(close + 2));
  std::string field;
  char state = 0;
  fields >> state;
  if (state == 'Z' || state == 'X') return std::nullopt;  // exited, not yet reaped
  for (int i = 4; i < 22; ++i) fields >> field;
  unsigned long long start = 0;
  if (!(fields >> start)) return std::nullopt;
  return start;
}

LocalExecutor::LocalExecutor() {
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
  PreparedLaunch p;
  const auto& f = spec.files;
  p.out = f.out();
  p.err = f.err();
  p.pid = f.pid();
  p.pid_tmp = p.pid + ".tmp";
  p.exit = f.exit();
  p.exit_tmp = p.exit + ".tmp";
  p.argv_storage = spec.command;
  p.argv_storage.front() = resolve_executable(p.argv_storage.front());
  for (auto& a : p.argv_storage) p.argv.push_back(a.data());
  p.argv.push_back(nullptr);
  // OpenMPI refuses root without these; ob1 halves mpirun's start-up here (DESIGN.md).
  const std::vector<std::string> mpi_defaults = {"OMPI_ALLOW_RUN_AS_ROOT=1",
                                                 "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1", "OMPI_MCA_pml=ob1"};
  for (char** e = environ; *e; ++e) p.env_storage.emplace_back(*e);
  for (const auto& d : mpi_defaults) {
    const auto key = d.substr(0, d.find('=') + 1);
    bool present = false;
    for (const auto& e : p.env_storage) present = present || e.rfind(key, 0) == 0;
    if (!present) p.env_storage.push_back(d);
  }
  for (auto& e : p.env_storage) p.envp.push_back(e.data());
  p.envp.push_back(nullptr);
  std::error_code ignored;
  std::filesystem::remove(f.exit(), ignored);

  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error(std::string("fork failed: ") + std::strerror(errno));
  if (pid == 0) supervise(p);
  return Job{f, pid};
}

bool LocalExecutor::was_started(const AttemptFiles& files) const {
  return std::filesystem::exists(files.pid()) || std::filesystem::exists(files.exit());
}

std::optional<Job> LocalExecutor::adopt(const AttemptFiles& files) {
  const auto pid = read_pid_file(files.pid());
  if (!pid) return std::nullopt;
  if (!same_process_alive(pid->first, pid->second) && !std::filesystem::exists(files.exit()))
    return std::nullopt;
  return Job{files, pid->first};
}

std::optional<ExitStatus> LocalExecutor::poll(const Job& job, bool& gone) {
  gone = false;
  if (auto status = read_exit_file(job.files.exit())) {
    int ignored = 0;
    ::waitpid(static_cast<pid_t>(job.process), &ignored, WNOHANG);  // reap it if it is our child
    return status;
  }
  int status = 0;
  const pid_t reaped = ::waitpid(static_cast<pid_t>(job.process), &status, WNOHANG);
  bool alive = reaped == 0;
  if (reaped < 0 && errno == ECHILD) {  // adopted after a restart: not our child
    const auto pid = read_pid_file(job.files.pid());
    alive = pid ? same_process_alive(pid->first, pid->second) : process_start_time(job.process).has_value();
  }
  if (alive) return std::nullopt;
  if (auto late = read_exit_file(job.files.exit())) return late;
  gone = true;
  return ExitStatus{std::nullopt, WIFSIGNALED(status) ? std::optional<int>(WTERMSIG(status)) : std::nullopt};
}

void LocalExecutor::terminate(const Job& job) {
  if (std::filesystem::exists(job.files.exit())) return;  // already ended: its pid may be reused by now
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
  // The solver has not started yet: the supervisor passes SIGTERM on once it has, if it is still ours.
  const auto pid = read_pid_file(job.files.pid());
  if (leaves.empty() && (!pid || same_process_alive(pid->first, pid->second))) leaves.push_back(supervisor);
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
