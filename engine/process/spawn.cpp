#include "engine/process/spawn.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <system_error>
#include <utility>

extern char** environ;

namespace fsidoe::process {
namespace {

class Descriptor {
 public:
  explicit Descriptor(int fd) : fd_(fd) {}
  Descriptor(Descriptor&& other) noexcept : fd_(std::exchange(other.fd_, -1)) {}
  Descriptor(const Descriptor&) = delete;
  Descriptor& operator=(const Descriptor&) = delete;
  Descriptor& operator=(Descriptor&&) = delete;
  ~Descriptor() { close(); }
  int get() const { return fd_; }
  void close() {
    if (fd_ >= 0) ::close(std::exchange(fd_, -1));
  }

 private:
  int fd_;
};

std::string reason(const std::string& what, int error) { return what + ": " + std::strerror(error); }

// Every redirection's source as a close-on-exec descriptor of ours above 2, so that no source is also a
// target when the child puts them in place.
std::vector<Descriptor> open_sources(const std::vector<Redirect>& redirects) {
  std::vector<Descriptor> sources;
  for (const auto& r : redirects) {
    if (r.target < 0 || r.target > 2)
      throw std::invalid_argument("a redirect to descriptor " + std::to_string(r.target) +
                                  ": only 0, 1 and 2 reach the child");
    const int fd = r.source >= 0 ? ::fcntl(r.source, F_DUPFD_CLOEXEC, 3)
                                 : ::open(r.path.c_str(), r.flags | O_CLOEXEC, 0644);
    if (fd < 0)
      throw SpawnError(r.source >= 0 ? reason("cannot pass on descriptor " + std::to_string(r.source), errno)
                                     : reason("cannot open " + r.path.string(), errno));
    sources.emplace_back(fd);
  }
  return sources;
}

// The program to execute: argv[0] itself when it names a directory, else the first executable of that
// name on PATH (as a shell finds it).
std::string program_path(const std::string& name) {
  if (name.empty()) throw SpawnError("cannot execute an empty program name");
  if (name.find('/') != std::string::npos) return name;
  const char* path = std::getenv("PATH");
  std::istringstream directories(path ? path : "/usr/local/bin:/usr/bin:/bin");
  for (std::string directory; std::getline(directories, directory, ':');) {
    const auto candidate = std::filesystem::path(directory.empty() ? "." : directory) / name;
    if (::access(candidate.c_str(), X_OK) == 0) return candidate.string();
  }
  throw SpawnError(reason("cannot execute " + name, ENOENT));
}

std::vector<char*> pointers(std::vector<std::string>& strings) {
  std::vector<char*> out;
  for (auto& s : strings) out.push_back(s.data());
  out.push_back(nullptr);
  return out;
}

// Every signal but SIGKILL and SIGSTOP, whose actions cannot change.
sigset_t every_signal() {
  sigset_t all;
  sigemptyset(&all);
  for (int s = 1; s < NSIG; ++s)
    if (s != SIGKILL && s != SIGSTOP) sigaddset(&all, s);  // glibc's own signals are refused, harmlessly
  return all;
}

struct Attributes {
  posix_spawnattr_t value;
  Attributes() { posix_spawnattr_init(&value); }
  ~Attributes() { posix_spawnattr_destroy(&value); }
};

struct FileActions {
  posix_spawn_file_actions_t value;
  FileActions() { posix_spawn_file_actions_init(&value); }
  ~FileActions() { posix_spawn_file_actions_destroy(&value); }
};

// posix_spawn (vfork + exec): no copy of the caller's page tables, and exec's error comes back as its
// return value.
pid_t spawn_child(const SpawnOptions& options, const std::string& program, char* const argv[],
                  char* const envp[], const std::vector<Descriptor>& sources) {
  FileActions actions;
  for (size_t i = 0; i < sources.size(); ++i)
    posix_spawn_file_actions_adddup2(&actions.value, sources[i].get(), options.redirects[i].target);
  posix_spawn_file_actions_addclosefrom_np(&actions.value, 3);
  Attributes attributes;
  sigset_t none;
  sigemptyset(&none);
  const sigset_t all = every_signal();
  posix_spawnattr_setsigmask(&attributes.value, &none);
  posix_spawnattr_setsigdefault(&attributes.value, &all);
  short flags = POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF;
  if (options.new_session) flags |= POSIX_SPAWN_SETSID;
  posix_spawnattr_setflags(&attributes.value, flags);
  pid_t pid = 0;
  if (const int error = posix_spawn(&pid, program.c_str(), &actions.value, &attributes.value, argv, envp))
    throw SpawnError(reason("cannot execute " + options.argv.front(), error));
  return pid;
}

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

// Forks twice: the middle process opens a session and exits at once, so the child is nobody's here. The
// child reports its pid and, if exec fails, exec's errno through a close-on-exec pipe (end of file after
// the pid: exec worked); the middle one writes only when it cannot fork (minus the errno). One writer at a
// time, so the reports never interleave.
pid_t spawn_detached(const SpawnOptions& options, const std::string& program, char* const argv[],
                     char* const envp[], const std::vector<Descriptor>& sources) {
  int report[2];
  if (::pipe2(report, O_CLOEXEC) != 0) throw SpawnError(reason("cannot make a pipe", errno));
  Descriptor read_end(report[0]), write_end(report[1]);
  std::vector<std::pair<int, int>> moves;  // prepared here: between fork and exec nothing allocates
  for (size_t i = 0; i < sources.size(); ++i)
    moves.emplace_back(sources[i].get(), options.redirects[i].target);
  sigset_t none;
  sigemptyset(&none);
  struct sigaction default_action {};
  default_action.sa_handler = SIG_DFL;
  const pid_t middle = ::fork();
  if (middle < 0) throw SpawnError(reason("cannot fork", errno));
  if (middle == 0) {
    ::setsid();
    const pid_t child = ::fork();
    if (child < 0) {
      const std::int64_t error = -errno;
      (void)!::write(write_end.get(), &error, sizeof error);
      ::_exit(1);
    }
    if (child > 0) ::_exit(0);
    const std::int64_t pid = ::getpid();
    (void)!::write(write_end.get(), &pid, sizeof pid);
    for (const auto& [source, target] : moves) ::dup2(source, target);
    // The report pipe stays open up to exec; everything else of the caller's is closed by it.
    ::close_range(3, ~0U, CLOSE_RANGE_CLOEXEC);
    ::sigprocmask(SIG_SETMASK, &none, nullptr);
    for (int s = 1; s < NSIG; ++s) ::sigaction(s, &default_action, nullptr);  // SIGKILL, SIGSTOP: refused
    ::execve(program.c_str(), argv, envp);
    const int error = errno;
    (void)!::write(write_end.get(), &error, sizeof error);
    ::_exit(127);
  }
  write_end.close();
  wait_for(middle);
  std::int64_t pid = 0;
  if (!read_exactly(read_end.get(), &pid, sizeof pid)) throw SpawnError(reason("cannot fork", EAGAIN));
  if (pid < 0) throw SpawnError(reason("cannot fork", static_cast<int>(-pid)));
  if (int error = 0; read_exactly(read_end.get(), &error, sizeof error))
    throw SpawnError(reason("cannot execute " + options.argv.front(), error));
  return static_cast<pid_t>(pid);
}

}  // namespace

Redirect Redirect::file(int target, std::filesystem::path path, int flags) {
  return {target, std::move(path), flags, -1};
}

Redirect Redirect::descriptor(int target, int source) { return {target, {}, 0, source}; }

pid_t spawn(const SpawnOptions& options) {
  if (options.argv.empty()) throw std::invalid_argument("spawn: no program");
  const std::string program = program_path(options.argv.front());
  const auto sources = open_sources(options.redirects);
  std::vector<std::string> arguments = options.argv;
  auto argv = pointers(arguments);
  std::vector<std::string> environment;
  if (options.environment) environment = *options.environment;
  auto envp = pointers(environment);
  char* const* env = options.environment ? envp.data() : environ;
  return options.detached ? spawn_detached(options, program, argv.data(), env, sources)
                          : spawn_child(options, program, argv.data(), env, sources);
}

int wait_for(pid_t pid) {
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) throw std::system_error(errno, std::generic_category(), "waitpid");
  return status;
}

}  // namespace fsidoe::process
