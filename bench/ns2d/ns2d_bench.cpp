// ns2d speed: wall time per fractional step at 512 x 256 cells and the pressure solve's iterations and
// time with GMRES + Jacobi (the reference study's), BoomerAMG (hypre) and GAMG, on the ranks it is run on:
//   mpirun -np 1 ns2d_bench    and    mpirun -np 2 ns2d_bench
// The flow: a box of 2 x 1 with a lid at Re = 100 (on the lid velocity and the height), started from rest
// and run -bench_warmup steps before -bench_steps timed ones, so that the pressure solves are those of a
// developing flow, not of the impulsive start. -bench_nx, -bench_ny change the grid; any other option
// (-ns2d_ksp_rtol, -ns2d_pc_hypre_boomeramg_..., -log_view) goes to PETSc.
#include <petscsys.h>

#include <cstdio>
#include <stdexcept>

#include "fluid/ns2d/fractional_step.hpp"

namespace {

using fsidoe::ns2d::FractionalStep;
using fsidoe::ns2d::GridSpec;
using fsidoe::ns2d::StaggeredGrid;

struct Timing {
  double seconds_per_step, poisson_seconds_per_step, poisson_iterations_per_step;
};

Timing run(const StaggeredGrid& grid, const char* pc, PetscInt warmup, PetscInt steps) {
  NS2D_CHECK(PetscOptionsSetValue(nullptr, "-ns2d_pc_type", pc));
  FractionalStep solver(grid, 1.0 / 100, 0.4 * grid.hx());  // CFL 0.4 under the lid
  for (PetscInt k = 0; k < warmup; ++k) solver.step();
  const long iterations = solver.poisson_iterations_total();
  const double poisson = solver.poisson_seconds_total();
  NS2D_CHECK(PetscBarrier(nullptr));
  const double start = MPI_Wtime();
  for (PetscInt k = 0; k < steps; ++k) solver.step();
  NS2D_CHECK(PetscBarrier(nullptr));
  const double elapsed = MPI_Wtime() - start;
  NS2D_CHECK(PetscOptionsClearValue(nullptr, "-ns2d_pc_type"));
  return {elapsed / steps, (solver.poisson_seconds_total() - poisson) / steps,
          static_cast<double>(solver.poisson_iterations_total() - iterations) / steps};
}

void bench() {
  PetscInt nx = 512, ny = 256, warmup = 10, steps = 10;
  NS2D_CHECK(PetscOptionsGetInt(nullptr, nullptr, "-bench_nx", &nx, nullptr));
  NS2D_CHECK(PetscOptionsGetInt(nullptr, nullptr, "-bench_ny", &ny, nullptr));
  NS2D_CHECK(PetscOptionsGetInt(nullptr, nullptr, "-bench_warmup", &warmup, nullptr));
  NS2D_CHECK(PetscOptionsGetInt(nullptr, nullptr, "-bench_steps", &steps, nullptr));
  if (steps < 1 || warmup < 0)
    throw std::invalid_argument("ns2d_bench: -bench_steps >= 1, -bench_warmup >= 0");
  GridSpec spec;
  spec.nx = static_cast<int>(nx);
  spec.ny = static_cast<int>(ny);
  spec.lx = 2;
  spec.walls.north_u = 1;
  const StaggeredGrid grid(PETSC_COMM_WORLD, spec);
  int ranks = 0;
  // MPI errors abort (MPI_ERRORS_ARE_FATAL), so MPI calls need no check.
  MPI_Comm_size(PETSC_COMM_WORLD, &ranks);
  NS2D_CHECK(PetscPrintf(PETSC_COMM_WORLD, "ns2d_bench: %d x %d cells, %d rank(s), %d timed steps after %d\n",
                         spec.nx, spec.ny, ranks, static_cast<int>(steps), static_cast<int>(warmup)));
  NS2D_CHECK(PetscPrintf(PETSC_COMM_WORLD, "%-16s %14s %16s %18s\n", "pressure PC", "s per step",
                         "Poisson s/step", "Poisson its/step"));
  const struct {
    const char *pc, *name;
  } preconditioners[] = {{PCJACOBI, "GMRES+Jacobi"}, {PCHYPRE, "GMRES+BoomerAMG"}, {PCGAMG, "GMRES+GAMG"}};
  for (const auto& p : preconditioners) {
    const Timing t = run(grid, p.pc, warmup, steps);
    NS2D_CHECK(PetscPrintf(PETSC_COMM_WORLD, "%-16s %14.4f %16.4f %18.1f\n", p.name, t.seconds_per_step,
                           t.poisson_seconds_per_step, t.poisson_iterations_per_step));
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (PetscInitialize(&argc, &argv, nullptr, nullptr) != 0) return 1;
  int status = 0;
  try {
    bench();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    status = 1;
  }
  return PetscFinalize() != 0 ? 1 : status;
}
