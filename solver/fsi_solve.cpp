// fsi-solve: runs one point of a campaign (docs/architecture.md, "The process boundary"). Built twice:
// fsi-solve runs panel2d points and hands ns2d points to fsi-solve-ns2d (FSIDOE_WITH_NS2D), which links
// PETSc.
#include <mpi.h>
#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <optional>
#include <system_error>

#include "solver/cases/runner.hpp"
#include "solver/io/atomic_file.hpp"
#include "solver/io/version.hpp"
#ifdef FSIDOE_WITH_NS2D
#include "solver/cases/ns2d_fluid.hpp"
#endif

namespace {

// Set by SIGTERM (the engine's walltime stop and its cancel): the run abandons or finishes its step and
// writes a checkpoint, or its watchdog ends it (cases/stop_watchdog.hpp). Read from the watchdog's thread
// too: a lock-free atomic, which a signal handler may set.
std::atomic<bool> stop_signal{false};
static_assert(std::atomic<bool>::is_always_lock_free);

extern "C" void on_sigterm(int) { stop_signal = true; }

#ifndef FSIDOE_WITH_NS2D
// Replaces this process by fsi-solve-ns2d with the same arguments (before MPI_Init: under mpirun every
// rank does so). Returns only if it cannot.
int run_as_ns2d_solver(char** argv) {
  const auto solver = std::filesystem::read_symlink("/proc/self/exe").parent_path() / "fsi-solve-ns2d";
  ::execv(solver.c_str(), argv);
  std::cerr << "fsi-solve: cannot execute " << solver.string()
            << " for this ns2d point: " << std::strerror(errno) << "\n";
  return 1;
}
#endif

// Open MPI's isolated singletons all take the same job id, so every one started without mpirun shares the
// session directory TMPDIR/ompi.HOST.UID/jf.0 and removes it at MPI_Finalize: a solver starting while
// another ends can find it gone (exit 1, "A call to mkdir was unable to create the desired directory";
// about one start in a hundred with four solvers starting at once). A singleton gets a base of its own,
// removed after MPI_Finalize; under mpirun or srun (whose ranks must find the launcher's) and where the
// user chose a base nothing changes.
class PrivateSingletonSessionBase {
 public:
  PrivateSingletonSessionBase() {
    for (const char* launched :
         {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "OMPI_MCA_orte_tmpdir_base"})
      if (std::getenv(launched)) return;
    std::string pattern = (std::filesystem::temp_directory_path() / "fsi-solve-XXXXXX").string();
    if (!::mkdtemp(pattern.data())) return;  // Open MPI's shared default then
    base_ = pattern;
    ::setenv("OMPI_MCA_orte_tmpdir_base", base_.c_str(), /*overwrite=*/1);
  }
  ~PrivateSingletonSessionBase() {
    std::error_code ignored;
    if (!base_.empty()) std::filesystem::remove_all(base_, ignored);
  }
  PrivateSingletonSessionBase(const PrivateSingletonSessionBase&) = delete;
  PrivateSingletonSessionBase& operator=(const PrivateSingletonSessionBase&) = delete;

 private:
  std::filesystem::path base_;
};

}  // namespace

int main(int argc, char** argv) {
  // First of all: a stop may come at any moment. A parent that spawns fsi-solve with SIGTERM blocked
  // closes the gap before main (a blocked signal waits, across execve too): it is unblocked below, once
  // the handler is there and this process knows it stays fsi-solve.
  std::signal(SIGTERM, on_sigterm);
  CLI::App app{"fsi-solve: partitioned FSI of one design point (the plunging airfoil or the flapping wing)"};
  std::string point_file, out_dir;
  app.add_option("point", point_file, "point file (JSON)")->required();
  app.add_option("--out", out_dir, "output directory (result.json, history.csv, checkpoint.bin)");
  bool check_only = false;
  app.add_flag("--check", check_only,
               "validate the point file and exit (0 valid, 2 invalid) without running");
  app.set_version_flag("--version", fsidoe::version_text());
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return fsidoe::cases::kInvalidInput;
  }

  if (check_only) return fsidoe::cases::check_point(point_file, std::cerr);
  if (out_dir.empty()) {
    std::cerr << "fsi-solve: --out is required\n";
    return fsidoe::cases::kInvalidInput;
  }
#ifndef FSIDOE_WITH_NS2D
  if (fsidoe::cases::wants_ns2d(point_file)) return run_as_ns2d_solver(argv);
#endif

  sigset_t term;
  sigemptyset(&term);
  sigaddset(&term, SIGTERM);
  pthread_sigmask(SIG_UNBLOCK, &term, nullptr);
  // Started without mpirun (one rank), Open MPI's singleton start-up launches a helper daemon: 0.12 s
  // and a burst of CPU per solver start, against 0.02 s isolated. fsi-solve never spawns processes, so
  // it needs no daemon; a user's own setting wins, and under mpirun or srun the setting is not used.
  ::setenv("OMPI_MCA_ess_singleton_isolated", "1", /*overwrite=*/0);
  // hwloc's x86 backend reads each core's CPUID by binding the process to one core after the other:
  // 0.03-0.17 s per start here, mostly waiting for each core in turn (the solvers run niced). Linux's
  // sysfs gives hwloc the same topology.
  ::setenv("HWLOC_COMPONENTS", "-x86", /*overwrite=*/0);
  const PrivateSingletonSessionBase session_base;  // outlives MPI_Finalize
  MPI_Init(&argc, &argv);
  // Again after MPI_Init (which takes a while), in case the MPI library replaced the handler.
  std::signal(SIGTERM, on_sigterm);
  int code = fsidoe::cases::kInvalidInput;
  {
#ifdef FSIDOE_WITH_NS2D
    // Up with the first fluid; down (before MPI_Finalize) after the request that refers to it.
    std::optional<fsidoe::cases::PetscSession> petsc;
#endif
    fsidoe::cases::RunRequest request;
    request.point_file = point_file;
    request.out_dir = out_dir;
    request.version = FSIDOE_GIT_DESCRIBE;
    request.stop_requested = [] { return stop_signal.load(); };
    request.stop_grace = std::chrono::milliseconds(500);
#ifdef FSIDOE_WITH_NS2D
    request.make_ns2d_fluid = [&petsc](const fsidoe::io::PointSpec& spec, MPI_Comm comm) {
      if (!petsc) petsc.emplace();
      return fsidoe::cases::make_ns2d_fluid(spec, comm);
    };
#endif
    try {
      code = fsidoe::cases::run_point(request, std::cout, std::cerr);
    } catch (const std::system_error& e) {
      std::cerr << "fsi-solve: " << e.what() << "\n";
      code = fsidoe::io::is_no_space(e.code()) ? fsidoe::cases::kNoSpace : 1;
    } catch (const std::exception& e) {
      std::cerr << "fsi-solve: " << e.what() << "\n";
      code = 1;
    }
  }
  MPI_Finalize();
  return code;
}
