#include "tests/unit/web/server_process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace fsidoe::test {
namespace {

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

ServerProcess::ServerProcess(const std::vector<std::string>& arguments,
                             const std::filesystem::path& directory)
    : out_(directory / "serve.out"), err_(directory / "serve.err") {
  const char* other = std::getenv("FSIDOE_SERVE_EXECUTABLE");  // another build's, to compare
  std::vector<std::string> argv = {other && *other ? other : FSIDOE_EXECUTABLE, "serve"};
  argv.insert(argv.end(), arguments.begin(), arguments.end());
  std::vector<char*> c_argv;
  for (auto& a : argv) c_argv.push_back(a.data());
  c_argv.push_back(nullptr);
  pid_ = ::fork();
  if (pid_ < 0) throw std::runtime_error("fork failed");
  if (pid_ == 0) {
    // The child: unblock what the test runner may block, point stdout and stderr at the files, exec.
    sigset_t none;
    sigemptyset(&none);
    ::sigprocmask(SIG_SETMASK, &none, nullptr);
    const int out = ::open(out_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    const int err = ::open(err_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    if (out < 0 || err < 0 || ::dup2(out, 1) < 0 || ::dup2(err, 2) < 0) ::_exit(127);
    ::execv(c_argv[0], c_argv.data());
    ::_exit(127);
  }
  const std::regex serving(R"(serving (http://\S+:(\d+)))");
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (std::chrono::steady_clock::now() < deadline) {
    std::smatch match;
    const std::string text = out();
    if (std::regex_search(text, match, serving)) {
      url_ = match[1];
      port_ = std::stoi(match[2]);
      return;
    }
    if (!alive()) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  const std::string output = out() + err();
  stop(1);
  throw std::runtime_error("fsidoe serve did not start: " + output);
}

ServerProcess::~ServerProcess() {
  if (stop(5) < 0 && pid_ > 0) {
    ::kill(pid_, SIGKILL);
    ::waitpid(pid_, nullptr, 0);
  }
}

std::string ServerProcess::out() const { return read_text(out_); }
std::string ServerProcess::err() const { return read_text(err_); }

bool ServerProcess::alive() {
  if (exit_code_ >= 0 || pid_ <= 0) return false;
  int status = 0;
  if (::waitpid(pid_, &status, WNOHANG) != pid_) return true;
  exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return false;
}

namespace {

// A number field of /proc/PID/status ("VmRSS:", "Threads:"), -1 when unreadable.
long status_field(pid_t pid, const std::string& field) {
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(status, line);)
    if (line.rfind(field, 0) == 0) return std::stol(line.substr(field.size()));
  return -1;
}

}  // namespace

long ServerProcess::resident_kib() const { return status_field(pid_, "VmRSS:"); }
long ServerProcess::threads() const { return status_field(pid_, "Threads:"); }

int ServerProcess::stop(double timeout_s) {
  if (!alive()) return exit_code_;
  ::kill(pid_, SIGTERM);
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::milliseconds(static_cast<long>(timeout_s * 1000));
  while (alive()) {
    if (std::chrono::steady_clock::now() > deadline) return -1;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return exit_code_;
}

}  // namespace fsidoe::test
