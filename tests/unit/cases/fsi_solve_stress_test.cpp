// fsi-solve started a few hundred times on short points of every kind (fluid panels, beam models,
// coupling methods, plates from stiff to light), some of them stopped by SIGTERM at a random moment
// (from its start-up to its end): every run must end as the process contract says (0 done, 3 diverged,
// 4 stopped), never crash. They start with SIGTERM blocked, which fsi-solve unblocks once its handler is
// in place: started without, a SIGTERM before main ends the process by the signal (exit 143 here in 25
// of 300 runs), whatever fsi-solve does. The browser test once saw a SIGSEGV in about one point in thirty;
// retries hid it. Four runs at a time (solvers starting while others end: Open MPI's shared singleton
// session directory failed about one start in a hundred so); about 20 s on the 2-core CI box. Label "stress";
// in a build with FSIDOE_SANITIZE (ASan/UBSan) also "sanitize", where a sanitizer's report fails the run
// (exit 1).
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <random>
#include <thread>

#include "tests/unit/cases/child_process.hpp"

namespace {

namespace fs = std::filesystem;
using fsidoe::testing::Child;
using fsidoe::testing::Finished;

constexpr int kRuns = 300;
constexpr int kParallel = 4;

nlohmann::json random_point(std::mt19937& random, int index) {
  const auto pick = [&](std::initializer_list<const char*> names) {
    return *(names.begin() + std::uniform_int_distribution<std::size_t>(0, names.size() - 1)(random));
  };
  const auto uniform = [&](double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(random);
  };
  const auto log_uniform = [&](double lo, double hi) {
    return std::pow(10.0, uniform(std::log10(lo), std::log10(hi)));
  };
  const int panels = std::uniform_int_distribution<int>(4, 40)(random);
  nlohmann::json coupling = {{"method", pick({"constant", "aitken", "iqn-ils"})},
                             {"max_iterations", std::uniform_int_distribution<int>(1, 60)(random)},
                             {"on_max_iterations", pick({"fail", "continue"})}};
  if (coupling["method"] == "constant") coupling["omega0"] = uniform(0.05, 0.5);
  return {{"campaign", "stress"},
          {"point", "p" + std::to_string(index)},
          {"case", "plunging_airfoil"},
          {"fluid",
           {{"model", "panel2d"},
            {"panels", panels},
            {"free_wake", uniform(0, 1) < 0.8},
            {"leading_edge_suction", uniform(0, 1) < 0.8}}},
          {"structure",
           {{"model", pick({"beam", "corotational"})},
            {"elements", std::uniform_int_distribution<int>(1, 20)(random)}}},
          {"coupling", coupling},
          {"time",
           {{"cycles", std::uniform_int_distribution<int>(1, 2)(random)},
            {"steps_per_cycle", std::uniform_int_distribution<int>(4, 40)(random)},
            {"average_last_cycles", 1}}},
          {"parameters",
           {{"Re", log_uniform(100, 1e5)},
            {"rho_star", log_uniform(0.1, 50)},
            {"h_s_star", log_uniform(3e-4, 1e-2)},
            {"St", uniform(0.02, 0.5)},
            {"h_a_star", uniform(0.05, 0.5)},
            {"nu", uniform(0, 0.45)},
            {"E_star", log_uniform(1e7, 1e11)}}}};
}

TEST(FsiSolveStress, HundredsOfShortRunsNeverCrash) {
  setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 0);
  setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 0);
  // In a sanitized build: LeakSanitizer counts the same 10.8 kB in 28 allocations in every run, from Open
  // MPI's and hwloc's start-up (and two 10-byte strdup calls whose caller does not symbolize): not
  // checked here; address and undefined-behaviour errors still fail a run.
  setenv("ASAN_OPTIONS", "detect_leaks=0", 0);
  const fs::path dir = fs::temp_directory_path() / ("fsi_solve_stress_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::mt19937 random(20261218);
  std::map<int, int> endings;
  std::vector<std::string> failures;
  struct Running {
    std::unique_ptr<Child> child;
    std::thread stopper;
    int index;
    bool stopped;
  };
  std::vector<Running> running;
  const auto finish = [&](Running& r) {
    const Finished f = r.child->wait();
    if (r.stopper.joinable()) r.stopper.join();
    ++endings[f.exit_code];
    const bool allowed = f.exit_code == 0 || f.exit_code == 3 || (r.stopped && f.exit_code == 4);
    if (!allowed)
      failures.push_back("run " + std::to_string(r.index) + " (point " +
                         (dir / std::to_string(r.index)).string() + ".json): exit " +
                         std::to_string(f.exit_code) + "\n" + f.err);
  };
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < kRuns; ++i) {
    if (static_cast<int>(running.size()) == kParallel) {
      finish(running.front());
      running.erase(running.begin());
    }
    const fs::path file = dir / (std::to_string(i) + ".json");
    std::ofstream(file) << random_point(random, i).dump();
    Running r;
    r.index = i;
    r.child = std::make_unique<Child>(
        std::vector<std::string>{FSI_SOLVE, file.string(), "--out", (dir / std::to_string(i)).string()},
        dir / (std::to_string(i) + ".err"), /*term_blocked=*/true);
    // One run in four gets SIGTERM after 0-60 ms: in MPI's start-up, inside a step, or after its end.
    r.stopped = std::uniform_int_distribution<int>(0, 3)(random) == 0;
    if (r.stopped) {
      const auto delay = std::chrono::microseconds(std::uniform_int_distribution<int>(0, 60000)(random));
      r.stopper = std::thread([child = r.child.get(), delay] {
        std::this_thread::sleep_for(delay);
        child->signal(SIGTERM);
      });
    }
    running.push_back(std::move(r));
  }
  for (auto& r : running) finish(r);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("%d runs of fsi-solve in %.1f s:", kRuns, seconds);
  for (const auto& [code, count] : endings) std::printf(" exit %d x %d", code, count);
  std::printf("\n");
  for (const auto& f : failures) ADD_FAILURE() << f;
  if (failures.empty()) fs::remove_all(dir);
}

}  // namespace
