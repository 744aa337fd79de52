// Engine overhead: the CPU fsidoe itself spends per design point (DOE + store + dispatch + ingest), with a
// zero-work solver, against the 2 ms bound of issue 2, beside the cost of one `mpirun -np 1` start and the
// store's size per point. Not a ctest test: run it by hand on a Release build.
//
// Usage: engine_overhead [N ...] [--fsidoe PATH] [--solver PATH] [--keep]
//   N: campaign sizes to run (default 10000); each is a fresh store in a temporary directory.
//
// fsidoe's own CPU time (user + sys, its children excluded) is read from /proc/PID/stat after it exits
// but before it is reaped (waitid WNOWAIT): the solver processes, their supervisors and their start-up are
// children, so they are not counted; the fork of each supervisor is (it is dispatch).
#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct Measured {
  int exit_code = -1;
  double wall_s = 0;
  double user_s = 0, sys_s = 0;                    // the process itself
  double children_user_s = 0, children_sys_s = 0;  // what it reaped (supervisors, solvers)
  long max_rss_kib = 0;                            // the largest of it and what it reaped
};

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// Runs argv with stdout and stderr to files; waits for the exit without reaping, reads the final times
// from /proc/PID/stat (fields 14-17), then reaps.
Measured run_measured(const std::vector<std::string>& argv, const fs::path& cwd, const fs::path& out,
                      const fs::path& err) {
  std::vector<std::string> storage = argv;
  std::vector<char*> args;
  for (auto& a : storage) args.push_back(a.data());
  args.push_back(nullptr);
  Measured m;
  const double start = now_s();
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    if (::chdir(cwd.c_str()) != 0) ::_exit(126);
    const int o = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int e = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(o, 1);
    ::dup2(e, 2);
    ::execv(args[0], args.data());
    ::_exit(127);
  }
  siginfo_t info{};
  while (::waitid(P_PID, static_cast<id_t>(pid), &info, WEXITED | WNOWAIT) != 0 && errno == EINTR) {
  }
  m.wall_s = now_s() - start;
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string stat((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::istringstream fields(stat.substr(stat.rfind(')') + 2));
  std::string field;
  for (int i = 3; i < 14; ++i) fields >> field;
  unsigned long long utime = 0, stime = 0, cutime = 0, cstime = 0;
  fields >> utime >> stime >> cutime >> cstime;
  const double tick = 1.0 / static_cast<double>(::sysconf(_SC_CLK_TCK));
  m.user_s = utime * tick;
  m.sys_s = stime * tick;
  m.children_user_s = cutime * tick;
  m.children_sys_s = cstime * tick;
  int status = 0;
  rusage usage{};
  ::wait4(pid, &status, 0, &usage);
  m.max_rss_kib = usage.ru_maxrss;
  m.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return m;
}

json campaign(int points) {
  return {{"name", "overhead"},
          {"case", "plunging_airfoil"},
          {"fixed", {{"Re", 9000}, {"nu", 0.3}, {"E_star", 2.1e10}}},
          {"variables",
           {{{"name", "St"}, {"min", 0.075}, {"max", 0.4}},
            {{"name", "h_s_star"}, {"min", 5.6e-4}, {"max", 4.23e-3}, {"scale", "log"}},
            {{"name", "rho_star"}, {"min", 2}, {"max", 20}, {"scale", "log"}},
            {{"name", "h_a_star"}, {"min", 0.1}, {"max", 0.3}}}},
          {"design", {{"training_points", points}, {"test_points", 0}, {"seed", 1}}},
          {"solver", {{"fluid", {{"model", "panel2d"}}}, {"ranks", 1}, {"timeout_s", 600}}},
          {"executor", {{"backend", "local"}, {"slots", 2}, {"retries", 0}}}};
}

std::uintmax_t size_if_exists(const fs::path& path) {
  std::error_code ignored;
  const auto size = fs::file_size(path, ignored);
  return ignored ? 0 : size;
}

std::uintmax_t tree_bytes(const fs::path& root) {
  std::uintmax_t total = 0;
  for (const auto& entry : fs::recursive_directory_iterator(root))
    if (entry.is_regular_file()) total += entry.file_size();
  return total;
}

double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  return values[values.size() / 2];
}

// One `mpirun -np 1 PROGRAM` start, with the environment the local executor gives (docs/architecture.md).
double mpirun_start_s(const fs::path& dir, const std::string& program) {
  const Measured m =
      run_measured({"/usr/bin/mpirun", "-np", "1", program}, dir, dir / "mpirun.out", dir / "mpirun.err");
  if (m.exit_code != 0)
    throw std::runtime_error("mpirun -np 1 " + program + " failed (see " + (dir / "mpirun.err").string() +
                             ")");
  return m.wall_s;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<int> sizes;
  std::string fsidoe = FSIDOE_BIN, solver = ZERO_WORK_SOLVER;
  bool keep = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--fsidoe" && i + 1 < argc)
      fsidoe = argv[++i];
    else if (a == "--solver" && i + 1 < argc)
      solver = argv[++i];
    else if (a == "--keep")
      keep = true;
    else if (!a.empty() && std::all_of(a.begin(), a.end(), ::isdigit))
      sizes.push_back(std::stoi(a));
    else {
      std::cerr << "usage: engine_overhead [N ...] [--fsidoe PATH] [--solver PATH] [--keep]\n";
      return 2;
    }
  }
  if (sizes.empty()) sizes = {10000};
  // The settings the local executor and the tests use for OpenMPI (docs/architecture.md), unless already set.
  ::setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 0);
  ::setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 0);
  ::setenv("OMPI_MCA_pml", "ob1", 0);
  ::unsetenv("FSIDOE_FAULT_PLAN");  // the fault solver's default: succeed at once

  std::string pattern = (fs::temp_directory_path() / "fsidoe-overhead-XXXXXX").string();
  if (!::mkdtemp(pattern.data())) {
    std::perror("mkdtemp");
    return 1;
  }
  const fs::path root = pattern;

  // mpirun itself, and an MPI program's MPI_Init + MPI_Finalize under it: the floor of a real point.
  double mpirun_s = 0;
  for (const char* program : {"/bin/true", MPI_NOOP}) {
    std::vector<double> times;
    for (int i = 0; i < 5; ++i) times.push_back(mpirun_start_s(root, program));
    mpirun_s = median(times);
    std::printf("mpirun -np 1 %s: %.3f s (median of 5; min %.3f, max %.3f)\n",
                fs::path(program).filename().c_str(), mpirun_s, *std::min_element(times.begin(), times.end()),
                *std::max_element(times.begin(), times.end()));
  }
  int status = 0;
  for (const int n : sizes) {
    const fs::path dir = root / ("n" + std::to_string(n));
    fs::create_directories(dir);
    std::ofstream(dir / "campaign.json") << campaign(n).dump(2) << "\n";

    // The design alone (validation + FCCD + maximin fill + nondim), printed and thrown away.
    const Measured design =
        run_measured({fsidoe, "design", (dir / "campaign.json").string(), "--format", "json"}, dir,
                     dir / "design.json", dir / "design.err");
    const Measured run = run_measured({fsidoe, "run", (dir / "campaign.json").string(), "--db",
                                       (dir / "store.db").string(), "--solver", solver, "--no-serve"},
                                      dir, dir / "run.out", dir / "run.err");
    if (design.exit_code != 0 || run.exit_code != 0) {
      std::fprintf(stderr, "N = %d: fsidoe design exited %d, fsidoe run exited %d (see %s)\n", n,
                   design.exit_code, run.exit_code, dir.c_str());
      status = 1;
      keep = true;
      continue;
    }
    const auto store_bytes = size_if_exists(dir / "store.db") + size_if_exists(dir / "store.db-wal") +
                             size_if_exists(dir / "store.db-shm");
    const double cpu = run.user_s + run.sys_s;
    const double per_point_ms = cpu / n * 1e3;
    std::printf("\nN = %d points (4 variables, 2 slots, zero-work solver %s)\n", n, solver.c_str());
    std::printf(
        "  fsidoe run: wall %.1f s (%.0f points/s); fsidoe's own CPU %.2f s (user %.2f + sys %.2f),\n"
        "              children (supervisors + solvers) %.2f s, excluded\n",
        run.wall_s, n / run.wall_s, cpu, run.user_s, run.sys_s, run.children_user_s + run.children_sys_s);
    std::printf("  of which the design alone (fsidoe design --format json): CPU %.2f s = %.3f ms per point\n",
                design.user_s + design.sys_s, (design.user_s + design.sys_s) / n * 1e3);
    std::printf("  per point: %.3f ms (bound 2 ms, ratio %.3f)\n", per_point_ms, per_point_ms / 2.0);
    std::printf("  per point without the design: %.3f ms (store + dispatch + ingest)\n",
                (cpu - design.user_s - design.sys_s) / n * 1e3);
    std::printf("  against one mpirun -np 1 start of an MPI program: %.3f ms = 1/%.0f of %.3f s\n",
                per_point_ms, mpirun_s * 1e3 / per_point_ms, mpirun_s);
    std::printf("  wall per point: %.2f ms at 2 slots (process starts of supervisor + solver included)\n",
                run.wall_s / n * 1e3);
    std::printf("  fsidoe's peak resident memory: %.1f MiB\n", run.max_rss_kib / 1024.0);
    std::printf("  store: %ju bytes = %.0f bytes per point\n", static_cast<std::uintmax_t>(store_bytes),
                static_cast<double>(store_bytes) / n);
    const auto files_bytes = tree_bytes(dir / "runs");
    std::printf("  point files (runs/): %ju bytes = %.0f bytes per point\n",
                static_cast<std::uintmax_t>(files_bytes), static_cast<double>(files_bytes) / n);
    std::fflush(stdout);
    if (per_point_ms > 2.0) status = 1;
  }
  if (keep)
    std::printf("\nkept %s\n", root.c_str());
  else
    fs::remove_all(root);
  return status;
}
