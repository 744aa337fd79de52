#include "engine/campaign/solver_check.hpp"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "engine/process/spawn.hpp"
#include "engine/scheduler/scheduler.hpp"

namespace fsidoe::campaign {
namespace {

namespace fs = std::filesystem;

// A fresh directory under the system's temporary one, removed with everything in it.
class TemporaryDirectory {
 public:
  TemporaryDirectory() {
    std::string name = (fs::temp_directory_path() / "fsidoe-check-XXXXXX").string();
    if (!::mkdtemp(name.data()))
      throw std::runtime_error("cannot check the solver settings: cannot create " + name + ": " +
                               std::strerror(errno));
    path_ = name;
  }
  TemporaryDirectory(const TemporaryDirectory&) = delete;
  TemporaryDirectory& operator=(const TemporaryDirectory&) = delete;
  ~TemporaryDirectory() {
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

std::string first_line(const fs::path& file) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  return line;
}

}  // namespace

std::vector<Issue> solver_settings_issues(const Campaign& campaign, const doe::DesignPoint& point,
                                          const std::vector<std::string>& solver) {
  if (solver.empty()) throw std::invalid_argument("solver_settings_issues: no solver command");
  const TemporaryDirectory directory;
  const fs::path point_path = directory.path() / "point.json", messages = directory.path() / "messages";
  store::PointRow row;
  row.label = point.id;
  row.physical = nlohmann::json(point.physical);
  {
    std::ofstream out(point_path);
    out << scheduler::point_file(campaign, row).dump();
    if (!out)
      throw std::runtime_error("cannot check the solver settings: cannot write " + point_path.string());
  }
  process::SpawnOptions check;
  check.argv = solver;
  check.argv.insert(check.argv.end(), {"--check", point_path.string()});
  check.redirects = {process::Redirect::file(0, "/dev/null", O_RDONLY),
                     process::Redirect::file(1, messages, O_WRONLY | O_CREAT | O_APPEND),
                     process::Redirect::file(2, messages, O_WRONLY | O_CREAT | O_APPEND)};
  int status = 0;
  try {
    status = process::wait_for(process::spawn(check));
  } catch (const process::SpawnError& e) {
    throw std::runtime_error(std::string("cannot check the solver settings: ") + e.what());
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return {};
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 2) {
    const std::string how = WIFEXITED(status) ? "exit code " + std::to_string(WEXITSTATUS(status))
                                              : "signal " + std::to_string(WTERMSIG(status));
    const std::string said = first_line(messages);
    throw std::runtime_error("cannot check the solver settings: `" + solver.front() +
                             " --check` ended with " + how + (said.empty() ? "" : ": " + said));
  }
  // Its messages name paths in the point file; in the campaign they sit under /solver.
  std::vector<Issue> issues;
  std::ifstream in(messages);
  for (std::string line; std::getline(in, line);) {
    const auto colon = line.find(": ");
    if (line.rfind("/", 0) == 0 && colon != std::string::npos)
      issues.push_back({"/solver" + line.substr(0, colon), line.substr(colon + 2)});
    else if (!line.empty())
      issues.push_back({"/solver", line});
  }
  return issues;
}

}  // namespace fsidoe::campaign
