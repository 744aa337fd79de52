// Flow past a circular cylinder at Re = 100 in a free stream (immersed boundary, bench/ns2d/
// cylinder_flow.hpp): the Strouhal number from the lift's upward zero crossings, mean C_D and the C_L
// amplitude over the whole cycles after -cyl_average_from, against the published ranges, and the wall
// time:   mpirun -np 2 ns2d_cylinder [-cyl_cells_per_diameter 20] [-cyl_end 100] [-cyl_average_from 60]
//         [-cyl_upstream 10] [-cyl_downstream 20] [-cyl_half_width 15] [-cyl_box_upstream 1.5]
//         [-cyl_box_downstream 4] [-cyl_box_half_width 1.5] [-cyl_ratio 1.05] [-cyl_cfl 0.3]
//         [-cyl_marker_retraction 0.3] [-cyl_history FILE]
// The history (t, C_D, C_L) is written before the analysis, which fails if the lift has not crossed
// zero upwards three times after -cyl_average_from.
// Any other option (-ns2d_pc_type, -log_view) goes to PETSc.
#include <petscsys.h>

#include <cstdio>
#include <stdexcept>

#include "bench/ns2d/cylinder_flow.hpp"
#include "bench/ns2d/petsc_bench_main.hpp"

namespace {

using fsidoe::ns2d::bench::CylinderForces;
using fsidoe::ns2d::bench::CylinderHistory;
using fsidoe::ns2d::bench::CylinderSetup;

void real_option(const char* name, double& value) {
  PetscReal v = value;
  NS2D_CHECK(PetscOptionsGetReal(nullptr, nullptr, name, &v, nullptr));
  value = v;
}

void bench() {
  CylinderSetup c;
  PetscInt cells = c.cells_per_diameter;
  NS2D_CHECK(PetscOptionsGetInt(nullptr, nullptr, "-cyl_cells_per_diameter", &cells, nullptr));
  c.cells_per_diameter = static_cast<int>(cells);
  real_option("-cyl_end", c.end);
  real_option("-cyl_average_from", c.average_from);
  real_option("-cyl_upstream", c.upstream);
  real_option("-cyl_downstream", c.downstream);
  real_option("-cyl_half_width", c.half_width);
  real_option("-cyl_box_upstream", c.box_upstream);
  real_option("-cyl_box_downstream", c.box_downstream);
  real_option("-cyl_box_half_width", c.box_half_width);
  real_option("-cyl_ratio", c.ratio);
  real_option("-cyl_cfl", c.cfl);
  real_option("-cyl_re", c.reynolds);
  real_option("-cyl_marker_retraction", c.marker_retraction);
  c.report_every = 10;
  char history[PETSC_MAX_PATH_LEN] = "";
  PetscBool write_history = PETSC_FALSE;
  NS2D_CHECK(
      PetscOptionsGetString(nullptr, nullptr, "-cyl_history", history, sizeof history, &write_history));
  int ranks = 0;
  MPI_Comm_size(PETSC_COMM_WORLD, &ranks);
  NS2D_CHECK(
      PetscPrintf(PETSC_COMM_WORLD,
                  "ns2d_cylinder: Re %.0f, D/h %d in [%.1f, %.1f] x [%.1f, %.1f] D, ratio %.3f outside, "
                  "domain %.1f D upstream, %.1f D downstream, %.1f D wide, CFL %.2f, t = 0..%.0f, "
                  "averaged from %.0f, %d rank(s)\n",
                  c.reynolds, c.cells_per_diameter, -c.box_upstream, c.box_downstream, -c.box_half_width,
                  c.box_half_width, c.ratio, c.upstream, c.downstream, 2 * c.half_width, c.cfl, c.end,
                  c.average_from, ranks));
  const CylinderHistory r = fsidoe::ns2d::bench::run_cylinder(PETSC_COMM_WORLD, c);
  if (write_history) {
    int rank = 0;
    MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
    if (rank == 0) {
      FILE* file = std::fopen(history, "w");
      if (file == nullptr) throw std::runtime_error(std::string("ns2d_cylinder: cannot write ") + history);
      std::fprintf(file, "t,C_D,C_L\n");
      for (size_t k = 0; k < r.time.size(); ++k)
        std::fprintf(file, "%.6f,%.6f,%.6f\n", r.time[k], r.drag[k], r.lift[k]);
      std::fclose(file);
    }
  }
  const CylinderForces f = fsidoe::ns2d::bench::analyse(r, c.average_from);
  const int steps = static_cast<int>(r.time.size());
  NS2D_CHECK(PetscPrintf(
      PETSC_COMM_WORLD,
      "%d x %d cells, %d steps in %.0f s (%.3f s/step), %d lift cycles analysed\n"
      "Strouhal      %.4f   (published 0.16-0.17: Liu et al. 1998 0.165, Lai & Peskin 2000 "
      "0.165; ratio to 0.165: %.3f)\n"
      "mean C_D      %.4f   (published 1.3-1.4: Liu et al. 1.35, Lai & Peskin 1.447; ratio "
      "to 1.35: %.3f)\n"
      "C_L amplitude %.4f   (Liu et al. 0.339, Lai & Peskin 0.330; first cycle of the "
      "window %.4f)\n",
      r.nx, r.ny, steps, r.wall_seconds, r.wall_seconds / steps, f.cycles, f.strouhal, f.strouhal / 0.165,
      f.mean_drag, f.mean_drag / 1.35, f.lift_amplitude, f.first_cycle_lift_amplitude));
}

}  // namespace

int main(int argc, char** argv) { return fsidoe::ns2d::bench::petsc_bench_main(argc, argv, bench); }
