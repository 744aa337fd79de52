// One point from its file to its outputs: what `fsi-solve POINT.json --out DIR` does (the process
// contract of docs/architecture.md, "The process boundary"). Every rank of `comm` runs the case (the fluid
// shares its wake work over them); rank 0 writes the files and the progress lines.
#pragma once

#include <mpi.h>

#include <chrono>
#include <functional>
#include <memory>
#include <ostream>
#include <string>

#include "solver/cases/fluid_model.hpp"
#include "solver/io/point_file.hpp"

namespace fsidoe::cases {

// kNoSpace: an output could not be written for want of space (sysexits' EX_TEMPFAIL): the engine runs the
// point again once there is space, without counting the attempt.
enum ExitCode { kDone = 0, kInvalidInput = 2, kDiverged = 3, kStopped = 4, kNoSpace = 75 };

struct RunRequest {
  std::string point_file;
  std::string out_dir;
  std::string version;  // goes into result.json
  MPI_Comm comm = MPI_COMM_WORLD;
  // Polled after every step and before every coupling iteration, on every rank; the run stops
  // (checkpoint of the last accepted step, exit code 4) as soon as any rank has seen it true.
  std::function<bool()> stop_requested;
  // With a grace > 0, a StopWatchdog (cases/stop_watchdog.hpp) also polls stop_requested, from a thread of
  // its own, and ends the process this long after a stop that the run has not honoured (a fluid solve
  // that cannot be interrupted): exit code 4 without a checkpoint. fsi-solve: 500 ms.
  std::chrono::milliseconds stop_grace{0};
  // The Navier–Stokes fluid for the points that ask for it (make_ns2d_fluid in cases/ns2d_fluid.hpp).
  // Only fsi-solve-ns2d links it: PETSc and its ~100 libraries cost a panel2d point's start 0.05 s of
  // dynamic linking, several times its whole run.
  std::function<std::unique_ptr<FluidModel>(const io::PointSpec&, MPI_Comm)> make_ns2d_fluid;
};

// Whether the point file asks for the ns2d fluid (false if it cannot be read or parsed: run_point then
// says what is wrong with it).
bool wants_ns2d(const std::string& point_file);

// Validates a point file without running it (`fsi-solve --check`): kDone, or kInvalidInput after writing
// "JSON-PATH: what is wrong" to `errors`. No MPI needed.
int check_point(const std::string& point_file, std::ostream& errors);

// Returns the process exit code; progress goes to `progress` (stdout), messages to `errors`.
int run_point(const RunRequest& request, std::ostream& progress, std::ostream& errors);

}  // namespace fsidoe::cases
