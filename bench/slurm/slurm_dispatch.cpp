// Dispatch overhead per point through Slurm beside the local executor's: the same campaign of N points
// with a zero-work solver (the fault solver without a plan: it writes its result and exits at once), run by
// `fsidoe run` once with "backend": "local" and once with "backend": "slurm" on a one-node cluster that this
// program starts (tests/slurm/cluster.sh) and stops again by pid. Per point, from the store and the files'
// times: submit (attempt row → sbatch answered, the job id file), wait + start (→ the solver's first
// write), solver, ingest (→ the attempt's end in the store); the total is submit → result ingested.
// Not a ctest test. Usage (as root): slurm_dispatch [N] [--slots S] [--keep]
#include <sqlite3.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

double now_s() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

// A file's modification time in seconds since the epoch (nanosecond resolution), or NaN without it.
double mtime_s(const fs::path& path) {
  struct stat s {};
  if (::stat(path.c_str(), &s) != 0) return std::nan("");
  return static_cast<double>(s.st_mtim.tv_sec) + 1e-9 * static_cast<double>(s.st_mtim.tv_nsec);
}

int run(const std::string& command) {
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128;
}

struct Phases {
  double submit = 0, start = 0, solver = 0, ingest = 0, total = 0;
};

struct Figures {
  Phases mean;
  double wall_s = 0;
  int points = 0;
};

Figures campaign(const fs::path& dir, const std::string& backend, int points, int slots) {
  fs::create_directories(dir);
  const json c = {
      {"name", "bench"},
      {"case", "plunging_airfoil"},
      {"fixed", {{"Re", 9000}, {"rho_star", 7.8}, {"h_a_star", 0.194}, {"nu", 0.3}, {"E_star", 2.1e10}}},
      {"variables",
       {{{"name", "St"}, {"min", 0.075}, {"max", 0.4}},
        {{"name", "h_s_star"}, {"min", 5.6e-4}, {"max", 4.23e-3}, {"scale", "log"}}}},
      {"design", {{"training_points", points}, {"test_points", 0}, {"seed", 1}}},
      {"solver", {{"fluid", {{"model", "panel2d"}}}, {"ranks", 1}, {"timeout_s", 600}}},
      {"executor", {{"backend", backend}, {"slots", slots}, {"retries", 0}}}};
  std::ofstream(dir / "campaign.json") << c.dump(2);
  const double start = now_s();
  const int code = run("cd '" + dir.string() +
                       "' && env -u FSIDOE_FAULT_PLAN '" FSIDOE_BIN
                       "' run campaign.json --db store.db --solver '" ZERO_WORK_SOLVER
                       "' --no-serve > run.out 2> run.err");
  Figures f;
  f.wall_s = now_s() - start;
  if (code != 0)
    throw std::runtime_error(backend + " campaign failed (see " + (dir / "run.err").string() + ")");

  sqlite3* db = nullptr;
  if (sqlite3_open_v2((dir / "store.db").c_str(), &db, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK)
    throw std::runtime_error("cannot open the store");
  sqlite3_stmt* s = nullptr;
  sqlite3_prepare_v2(db,
                     "SELECT p.label, a.number, a.started_at, a.ended_at FROM attempts a JOIN points p ON "
                     "p.id = a.point_id WHERE a.outcome = 'done'",
                     -1, &s, nullptr);
  while (sqlite3_step(s) == SQLITE_ROW) {
    const fs::path point = dir / "runs" / "bench" / reinterpret_cast<const char*>(sqlite3_column_text(s, 0));
    const std::string attempt = "attempt-" + std::to_string(sqlite3_column_int(s, 1));
    const double begun = sqlite3_column_double(s, 2), ended = sqlite3_column_double(s, 3);
    // The job id file (Slurm) or the supervisor's pid file (local): the launch has returned.
    const double submitted = mtime_s(point / (attempt + (backend == "slurm" ? ".jobid" : ".pid")));
    const double solver_started = mtime_s(point / "launches.log");
    const double solver_done = mtime_s(point / "result.json");
    f.mean.submit += submitted - begun;
    f.mean.start += solver_started - submitted;
    f.mean.solver += solver_done - solver_started;
    f.mean.ingest += ended - solver_done;
    f.mean.total += ended - begun;
    ++f.points;
  }
  sqlite3_finalize(s);
  sqlite3_close(db);
  if (f.points != points) throw std::runtime_error(backend + ": not every point is done");
  for (double* x : {&f.mean.submit, &f.mean.start, &f.mean.solver, &f.mean.ingest, &f.mean.total})
    *x /= points;
  return f;
}

void print(const std::string& backend, const Figures& f, int slots) {
  std::printf(
      "%-6s %3d points, %d slots: %.3f s per point submit -> ingested (submit %.3f, wait+start %.3f, "
      "solver %.3f, ingest %.3f); campaign wall %.2f s = %.3f s per point\n",
      backend.c_str(), f.points, slots, f.mean.total, f.mean.submit, f.mean.start, f.mean.solver,
      f.mean.ingest, f.wall_s, f.wall_s / f.points);
}

}  // namespace

int main(int argc, char** argv) {
  int points = 50, slots = 2;
  bool keep = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--slots" && i + 1 < argc)
      slots = std::atoi(argv[++i]);
    else if (a == "--keep")
      keep = true;
    else
      points = std::atoi(a.c_str());
  }
  std::string pattern = (fs::temp_directory_path() / "fsidoe-slurm-bench-XXXXXX").string();
  if (!::mkdtemp(pattern.data())) return 1;
  const fs::path root = pattern;
  fs::permissions(root, fs::perms::others_exec | fs::perms::group_exec, fs::perm_options::add);  // munged
  const fs::path cluster = root / "cluster";
  int code = 0;
  try {
    const auto local = campaign(root / "local", "local", points, slots);
    print("local", local, slots);
    if (run("'" CLUSTER_SCRIPT "' start '" + cluster.string() + "' > '" + (root / "cluster.log").string() +
            "' 2>&1") != 0)
      throw std::runtime_error("the cluster did not start (see " + (root / "cluster.log").string() + ")");
    setenv("SLURM_CONF", (cluster / "slurm.conf").c_str(), 1);
    const auto slurm = campaign(root / "slurm", "slurm", points, slots);
    print("slurm", slurm, slots);
    std::printf("dispatch overhead per point, slurm / local: %.3f s / %.3f s = %.1fx\n", slurm.mean.total,
                local.mean.total, slurm.mean.total / local.mean.total);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "slurm_dispatch: %s\n", e.what());
    code = 1;
  }
  run("'" CLUSTER_SCRIPT "' stop '" + cluster.string() + "' >> '" + (root / "cluster.log").string() +
      "' 2>&1");
  if (keep || code != 0)
    std::printf("kept %s\n", root.c_str());
  else
    fs::remove_all(root);
  return code;
}
