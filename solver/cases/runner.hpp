// One point from its file to its outputs: what `fsi-solve POINT.json --out DIR` does (the process
// contract of DESIGN.md, "The process boundary"). Every rank of `comm` runs the case (the fluid
// shares its wake work over them); rank 0 writes the files and the progress lines.
#pragma once

#include <mpi.h>

#include <functional>
#include <ostream>
#include <string>

namespace fsidoe::cases {

enum ExitCode { kDone = 0, kInvalidInput = 2, kDiverged = 3, kStopped = 4 };

struct RunRequest {
  std::string point_file;
  std::string out_dir;
  std::string version;  // goes into result.json
  MPI_Comm comm = MPI_COMM_WORLD;
  // Polled after every step on every rank; the run stops (checkpoint, exit code 4) as soon as any
  // rank has seen it true.
  std::function<bool()> stop_requested;
};

// Validates a point file without running it (`fsi-solve --check`): kDone, or kInvalidInput after writing
// "JSON-PATH: what is wrong" to `errors`. No MPI needed.
int check_point(const std::string& point_file, std::ostream& errors);

// Returns the process exit code; progress goes to `progress` (stdout), messages to `errors`.
int run_point(const RunRequest& request, std::ostream& progress, std::ostream& errors);

}  // namespace fsidoe::cases
