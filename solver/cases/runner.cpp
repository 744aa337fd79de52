#include "solver/cases/runner.hpp"

#include <chrono>
#include <filesystem>
#include <optional>
#include <sstream>

#include "solver/cases/panel2d_fluid.hpp"
#include "solver/cases/plunging_airfoil.hpp"
#include "solver/cases/stop_watchdog.hpp"
#include "solver/coupling/config/coupling_config.hpp"
#include "solver/io/binary_io.hpp"
#include "solver/io/checkpoint.hpp"
#include "solver/io/output.hpp"
#include "solver/io/point_file.hpp"

namespace fsidoe::cases {
namespace {

struct RunContext {
  const RunRequest& request;
  const io::PointSpec& spec;
  int rank, ranks;
  std::string dir;
};

nlohmann::json base_result(const RunContext& c, const PlungingAirfoil& airfoil, double wall_s) {
  nlohmann::json nondim_block = nlohmann::json::object();
  for (const auto& [name, value] : nondim::to_map(c.spec.scaling)) nondim_block[name] = value;
  return {{"nondim", nondim_block},
          {"cost",
           {{"wall_s", wall_s},
            {"ranks", c.ranks},
            {"steps", airfoil.step()},
            {"fsi_iterations", airfoil.fsi_iterations()}}},
          {"solver",
           {{"version", c.request.version},
            {"fluid", c.spec.fluid.model},
            {"coupling", coupling::method_name(c.spec.coupling.method)}}}};
}

void write_outputs(const RunContext& c, const PlungingAirfoil& airfoil, const nlohmann::json& result) {
  io::write_atomically(c.dir + "/history.csv", io::history_csv(airfoil.history()));
  io::write_atomically(c.dir + "/result.json", result.dump(2) + "\n");
}

std::unique_ptr<FluidModel> make_fluid(const RunRequest& request, const io::PointSpec& spec, MPI_Comm comm) {
  if (spec.fluid.model == "ns2d") return request.make_ns2d_fluid(spec, comm);
  return std::make_unique<Panel2dFluid>(spec.fluid.panel2d, comm);
}

}  // namespace

bool wants_ns2d(const std::string& point_file) {
  try {
    return io::parse_point_text(io::read_file(point_file)).fluid.model == "ns2d";
  } catch (const std::exception&) {
    return false;
  }
}

int check_point(const std::string& point_file, std::ostream& errors) {
  try {
    io::parse_point_text(io::read_file(point_file));
    return kDone;
  } catch (const io::ConfigError& e) {
    errors << e.what() << "\n";
  } catch (const std::runtime_error& e) {
    errors << "/: " << e.what() << "\n";
  }
  return kInvalidInput;
}

int run_point(const RunRequest& request, std::ostream& progress, std::ostream& errors) {
  const auto start = std::chrono::steady_clock::now();
  int rank = 0, ranks = 1;
  MPI_Comm_rank(request.comm, &rank);
  MPI_Comm_size(request.comm, &ranks);

  io::PointSpec spec;
  std::string point_bytes;
  try {
    try {
      point_bytes = io::read_file(request.point_file);
    } catch (const std::runtime_error& e) {
      throw io::ConfigError("/", e.what());
    }
    spec = io::parse_point_text(point_bytes);  // the very bytes that the checkpoint's hash covers
  } catch (const io::ConfigError& e) {
    if (rank == 0) errors << e.what() << "\n";
    return kInvalidInput;
  }
  if (spec.fluid.model == "ns2d" && !request.make_ns2d_fluid) {
    if (rank == 0) errors << "/fluid/model: \"ns2d\" is run by fsi-solve-ns2d, not by this program\n";
    return kInvalidInput;
  }
  const RunContext context{request, spec, rank, ranks, request.out_dir};
  if (rank == 0) std::filesystem::create_directories(request.out_dir);
  MPI_Barrier(request.comm);

  auto fresh_case = [&] {
    return std::make_unique<PlungingAirfoil>(spec, make_fluid(request, spec, request.comm));
  };
  std::unique_ptr<PlungingAirfoil> owned = fresh_case();
  const std::uint64_t hash = io::fnv1a_hash(point_bytes);
  const std::string checkpoint_path = request.out_dir + "/checkpoint.bin";
  double earlier_wall_s = 0;  // time spent before the checkpoint we resume from
  if (const auto state = io::read_checkpoint(checkpoint_path, hash)) {
    try {
      std::istringstream in(*state);
      io::binary::read(in, earlier_wall_s);
      owned->load(in);
      if (rank == 0) errors << "resuming from checkpoint at step " << owned->step() << "\n";
    } catch (const std::runtime_error& e) {
      if (rank == 0) errors << "ignoring unreadable checkpoint.bin (" << e.what() << "): starting afresh\n";
      earlier_wall_s = 0;
      owned = fresh_case();
    }
  } else if (std::filesystem::exists(checkpoint_path) && rank == 0) {
    errors << "ignoring checkpoint.bin: not a checkpoint of this point file\n";
  }
  PlungingAirfoil& airfoil = *owned;
  auto wall_s = [&] {
    return earlier_wall_s + std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };

  // Every rank asks, every rank learns whether any has seen the stop: all take the same way out.
  const auto stop_seen = [&] {
    int stop = request.stop_requested && request.stop_requested() ? 1 : 0;
    MPI_Allreduce(MPI_IN_PLACE, &stop, 1, MPI_INT, MPI_MAX, request.comm);
    return stop != 0;
  };
  airfoil.set_stop_check(stop_seen);
  std::optional<StopWatchdog> watchdog;
  if (request.stop_requested && request.stop_grace.count() > 0)
    watchdog.emplace(request.stop_requested, request.stop_grace, kStopped);
  const auto write_checkpoint = [&](const std::string& why) {
    if (watchdog) watchdog->finishing();
    // Every rank: a distributed fluid gathers its fields collectively.
    std::ostringstream state;
    io::binary::write(state, wall_s());
    airfoil.save(state);
    if (rank == 0) {
      io::write_checkpoint(checkpoint_path, hash, state.str());
      io::write_atomically(request.out_dir + "/history.csv", io::history_csv(airfoil.history()));
      errors << why << ": checkpoint written\n";
    }
    return kStopped;
  };

  io::ProgressReporter reporter(progress, airfoil.steps());
  while (!airfoil.finished()) {
    if (watchdog) watchdog->set_step(airfoil.step() + 1);
    try {
      const io::HistoryRow& row = airfoil.advance();
      if (rank == 0 && !airfoil.last_retry_reason().empty())
        errors << "step " << airfoil.step()
               << " iterated again without the IQN-ILS differences of earlier steps ("
               << airfoil.last_retry_reason() << ")\n";
      if (rank == 0) reporter.report(row.t, airfoil.step(), row.n_fsi, airfoil.last_residual());
    } catch (const StepInterrupted&) {
      std::ostringstream why;
      why << "stopped during step " << airfoil.step() + 1 << " of " << airfoil.steps()
          << " (its coupling iterations abandoned) at step " << airfoil.step();
      return write_checkpoint(why.str());
    } catch (const DivergenceError& e) {
      if (watchdog) watchdog->finishing();
      if (rank == 0) {
        errors << "diverged: " << e.what() << "\n";
        nlohmann::json result = base_result(context, airfoil, wall_s());
        result["status"] = "diverged";
        result["message"] = e.what();
        write_outputs(context, airfoil, result);
      }
      return kDiverged;
    }
    if (stop_seen() && !airfoil.finished()) {
      std::ostringstream why;
      why << "stopped at step " << airfoil.step() << " of " << airfoil.steps();
      return write_checkpoint(why.str());
    }
  }

  if (watchdog) watchdog->finishing();
  if (rank == 0) {
    const Objectives o = airfoil.objectives();
    nlohmann::json result = base_result(context, airfoil, wall_s());
    result["status"] = "converged";
    result["objectives"] = {
        {"thrust", o.thrust}, {"bending_deg", o.bending_deg}, {"twist_deg", o.twist_deg}, {"n_fsi", o.n_fsi}};
    nlohmann::json warnings = nlohmann::json::array();
    if (airfoil.unconverged_steps() > 0)
      warnings.push_back(std::to_string(airfoil.unconverged_steps()) +
                         " steps stopped at max_iterations unconverged (on_max_iterations: continue)");
    if (airfoil.retried_steps() > 0)
      warnings.push_back(std::to_string(airfoil.retried_steps()) +
                         " steps broke down and were iterated again without IQN-ILS's reused differences");
    if (!warnings.empty()) result["warnings"] = warnings;
    write_outputs(context, airfoil, result);
    std::filesystem::remove(checkpoint_path);
  }
  return kDone;
}

}  // namespace fsidoe::cases
