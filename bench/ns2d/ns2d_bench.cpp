// ns2d speed: wall time per fractional step at 512 x 256 cells and the pressure solve's iterations and
// time with GMRES + Jacobi (the reference study's), GMRES and CG + BoomerAMG (hypre, the default) and
// GMRES + GAMG, on the ranks it is run on:
//   mpirun -np 1 ns2d_bench    and    mpirun -np 2 ns2d_bench
// The flow: a box of 2 x 1 with a lid at Re = 100 (on the lid velocity and the height), started from rest
// and run -bench_warmup steps with the default solver before the solver is switched and -bench_steps
// timed (-bench_jacobi_steps for GMRES + Jacobi, ~120 s a step), so that the pressure solves are those
// of a developing flow, not of the impulsive start; the switched preconditioner's set-up is not timed.
// -bench_nx, -bench_ny change the grid; any other option (-ns2d_ksp_rtol, -log_view) goes to PETSc.
#include <petscsys.h>

#include <cstdio>
#include <stdexcept>

#include "bench/ns2d/petsc_bench_main.hpp"
#include "solver/fluid/ns2d/fractional_step.hpp"

namespace {

using fsidoe::ns2d::FractionalStep;
using fsidoe::ns2d::GridSpec;
using fsidoe::ns2d::StaggeredGrid;

struct Timing {
  double seconds_per_step, poisson_seconds_per_step, poisson_iterations_per_step;
};

Timing run(const StaggeredGrid& grid, KSPType ksp, PCType pc, PetscInt warmup, PetscInt steps) {
  FractionalStep solver(grid, 1.0 / 100, 0.4 * grid.hx());  // CFL 0.4 under the lid
  for (PetscInt k = 0; k < warmup; ++k) solver.step();
  KSP poisson = solver.poisson_solver();
  PC preconditioner = nullptr;
  NS2D_CHECK(KSPSetType(poisson, ksp));
  NS2D_CHECK(KSPGetPC(poisson, &preconditioner));
  NS2D_CHECK(PCSetType(preconditioner, pc));
  NS2D_CHECK(KSPSetUp(poisson));
  const long iterations = solver.poisson_iterations_total();
  const double poisson_seconds = solver.poisson_seconds_total();
  NS2D_CHECK(PetscBarrier(nullptr));
  const double start = MPI_Wtime();
  for (PetscInt k = 0; k < steps; ++k) solver.step();
  NS2D_CHECK(PetscBarrier(nullptr));
  const double elapsed = MPI_Wtime() - start;
  return {elapsed / steps, (solver.poisson_seconds_total() - poisson_seconds) / steps,
          static_cast<double>(solver.poisson_iterations_total() - iterations) / steps};
}

void bench() {
  PetscInt nx = 512, ny = 256, warmup = 10, steps = 10, jacobi_steps = 1;
  NS2D_CHECK(PetscOptionsGetInt(nullptr, nullptr, "-bench_nx", &nx, nullptr));
  NS2D_CHECK(PetscOptionsGetInt(nullptr, nullptr, "-bench_ny", &ny, nullptr));
  NS2D_CHECK(PetscOptionsGetInt(nullptr, nullptr, "-bench_warmup", &warmup, nullptr));
  NS2D_CHECK(PetscOptionsGetInt(nullptr, nullptr, "-bench_steps", &steps, nullptr));
  NS2D_CHECK(PetscOptionsGetInt(nullptr, nullptr, "-bench_jacobi_steps", &jacobi_steps, nullptr));
  if (steps < 1 || jacobi_steps < 0 || warmup < 0)
    throw std::invalid_argument(
        "ns2d_bench: -bench_steps >= 1, -bench_jacobi_steps >= 0, -bench_warmup >= 0");
  GridSpec spec;
  spec.nx = static_cast<int>(nx);
  spec.ny = static_cast<int>(ny);
  spec.lx = 2;
  spec.walls.north_u = 1;
  const StaggeredGrid grid(PETSC_COMM_WORLD, spec);
  int ranks = 0;
  // MPI errors abort (MPI_ERRORS_ARE_FATAL), so MPI calls need no check.
  MPI_Comm_size(PETSC_COMM_WORLD, &ranks);
  NS2D_CHECK(PetscPrintf(PETSC_COMM_WORLD,
                         "ns2d_bench: %d x %d cells, %d rank(s), %d timed steps (GMRES+Jacobi %d) after %d\n",
                         spec.nx, spec.ny, ranks, static_cast<int>(steps), static_cast<int>(jacobi_steps),
                         static_cast<int>(warmup)));
  NS2D_CHECK(PetscPrintf(PETSC_COMM_WORLD, "%-16s %14s %16s %18s\n", "pressure PC", "s per step",
                         "Poisson s/step", "Poisson its/step"));
  const struct {
    KSPType ksp;
    PCType pc;
    const char* name;
    PetscInt steps;
  } solvers[] = {{KSPGMRES, PCJACOBI, "GMRES+Jacobi", jacobi_steps},
                 {KSPGMRES, PCHYPRE, "GMRES+BoomerAMG", steps},
                 {KSPCG, PCHYPRE, "CG+BoomerAMG", steps},
                 {KSPGMRES, PCGAMG, "GMRES+GAMG", steps}};
  for (const auto& p : solvers) {
    if (p.steps == 0) continue;
    const Timing t = run(grid, p.ksp, p.pc, warmup, p.steps);
    NS2D_CHECK(PetscPrintf(PETSC_COMM_WORLD, "%-16s %14.4f %16.4f %18.1f\n", p.name, t.seconds_per_step,
                           t.poisson_seconds_per_step, t.poisson_iterations_per_step));
  }
}

}  // namespace

int main(int argc, char** argv) { return fsidoe::ns2d::bench::petsc_bench_main(argc, argv, bench); }
