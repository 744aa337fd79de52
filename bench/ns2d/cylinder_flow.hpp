// Flow past a fixed circular cylinder in a free stream with the direct-forcing immersed boundary, and
// its Strouhal number and force coefficients, for bench/ns2d/ns2d_cylinder and the long ns2d test.
// Reference values at Re = 100: St 0.164-0.165, mean C_D 1.35-1.45, C_L amplitude 0.33-0.34 (Liu, Zheng &
// Sung 1998, J. Comput. Phys. 139; Lai & Peskin 2000, J. Comput. Phys. 160).
#pragma once

#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "solver/fluid/ns2d/fractional_step.hpp"

namespace fsidoe::ns2d::bench {

struct CylinderSetup {
  double reynolds = 100;                                   // U D / nu
  int cells_per_diameter = 20;                             // D / h
  double upstream = 10, downstream = 20, half_width = 15;  // domain, in diameters from the centre
  // Uniform cells over [-box_upstream, box_downstream] x [-box_half_width, box_half_width], widths
  // growing by `ratio` per cell outside.
  double box_upstream = 1.5, box_downstream = 4, box_half_width = 1.5, ratio = 1.05;
  double cfl = 0.3;          // U dt / h: 0.5 diverged once the wake formed (AB2 + QUICK, local speeds ~1.5 U)
  double end = 100;          // t U / D
  double average_from = 60;  // the window analysed: [average_from, end]
  // Markers this many grid spacings inside the surface (Breugem 2012, J. Comput. Phys. 231): the
  // regularized kernel spreads the forcing half a kernel width outwards, thickening the body: C_D 1.428
  // at D/h 20 with the markers on the surface, 1.383 with 0.3 (and a half-width of 15 D).
  double marker_retraction = 0.3;
  double spin_until = 3;  // a rotation of the body (surface speed U/2) that breaks the symmetry
  ConvectionScheme convection = ConvectionScheme::quick;
  double report_every = 0;  // print t, C_D, C_L this often (0: never)
};

// Every step's force coefficients, and the run's cost.
struct CylinderHistory {
  std::vector<double> time, drag, lift;
  int nx = 0, ny = 0;
  double wall_seconds = 0;
};

struct CylinderForces {
  double strouhal = 0, mean_drag = 0, lift_amplitude = 0;
  double first_cycle_lift_amplitude = 0;  // of the window's first cycle: saturation shows as equal values
  int cycles = 0;
};

// Upward zero crossings of `lift` (linear interpolation) at t >= from.
inline std::vector<double> upward_crossings(const std::vector<double>& t, const std::vector<double>& lift,
                                            double from) {
  std::vector<double> crossings;
  for (size_t k = 1; k < t.size(); ++k)
    if (t[k - 1] >= from && lift[k - 1] < 0 && lift[k] >= 0)
      crossings.push_back(t[k - 1] + (t[k] - t[k - 1]) * (-lift[k - 1]) / (lift[k] - lift[k - 1]));
  return crossings;
}

// D = 1, U = 1, the cylinder at the origin. Forces on the body per unit density and span: minus the
// markers' forces on the fluid times their volume, C = 2 F / (U^2 D). The momentum of the fluid inside
// the body is left out: direct forcing keeps it at rest up to the markers' slip, so its rate of change
// averages to zero over a cycle.
inline CylinderHistory run_cylinder(MPI_Comm comm, const CylinderSetup& c) {
  constexpr double kPi = 3.14159265358979323846;
  GridSpec spec;
  spec.x0 = -c.upstream;
  spec.y0 = -c.half_width;
  spec.lx = c.upstream + c.downstream;
  spec.ly = 2 * c.half_width;
  const double h = 1.0 / c.cells_per_diameter;
  spec.stretch_x = Stretching{h, -c.box_upstream, c.box_downstream, c.ratio};
  spec.stretch_y = Stretching{h, -c.box_half_width, c.box_half_width, c.ratio};
  spec.free_stream = true;
  const StaggeredGrid grid(comm, spec);
  const double dt = c.cfl * h;
  FractionalStep solver(grid, 1 / c.reynolds, dt, c.convection);

  // Markers one grid spacing apart (Uhlmann 2005).
  const double radius = 0.5 - c.marker_retraction * h;
  const int count = static_cast<int>(std::lround(2 * kPi * radius / h));
  const double segment = 2 * kPi * radius / count;
  Markers markers;
  for (int k = 0; k < count; ++k)
    markers.push_back({radius * std::cos(2 * kPi * k / count), radius * std::sin(2 * kPi * k / count)});
  solver.set_immersed_boundary(markers, segment);
  const auto set_spin = [&](double surface_speed) {
    PetscInt low = 0, high = 0;
    NS2D_CHECK(VecGetOwnershipRange(solver.marker_velocity(), &low, &high));
    PetscScalar* a = nullptr;
    NS2D_CHECK(VecGetArray(solver.marker_velocity(), &a));
    for (PetscInt row = low; row < high; ++row) {
      const auto& m = markers[row / 2];
      // (-y, x) / r for a counter-clockwise spin.
      a[row - low] = surface_speed * (row % 2 == 0 ? -m[1] : m[0]) / radius;
    }
    NS2D_CHECK(VecRestoreArray(solver.marker_velocity(), &a));
  };

  CylinderHistory r;
  r.nx = grid.spec().nx;
  r.ny = grid.spec().ny;
  const double start = MPI_Wtime();
  set_spin(0.5);
  bool spinning = true;
  while (solver.time() < c.end - 0.5 * dt) {
    if (spinning && solver.time() >= c.spin_until) {
      set_spin(0);
      spinning = false;
    }
    solver.step();
    PetscScalar force[2] = {0, 0};
    NS2D_CHECK(VecStrideSumAll(solver.marker_force(), force));
    r.time.push_back(solver.time());
    r.drag.push_back(-2 * force[0] * solver.marker_volume());
    r.lift.push_back(-2 * force[1] * solver.marker_volume());
    if (c.report_every > 0 && std::fmod(solver.time() + 0.5 * dt, c.report_every) < dt)
      NS2D_CHECK(PetscPrintf(comm, "  t %6.1f  C_D %.4f  C_L %+.4f  (%.0f s)\n", solver.time(), r.drag.back(),
                             r.lift.back(), MPI_Wtime() - start));
  }
  r.wall_seconds = MPI_Wtime() - start;
  return r;
}

// St = f D / U from the mean period between the first and the last upward zero crossing of the lift
// after `from`, mean C_D and the C_L amplitude over those whole cycles.
inline CylinderForces analyse(const CylinderHistory& h, double from) {
  const std::vector<double> crossings = upward_crossings(h.time, h.lift, from);
  if (crossings.size() < 3)
    throw std::runtime_error("cylinder: fewer than two lift cycles after t = " + std::to_string(from));
  CylinderForces r;
  r.cycles = static_cast<int>(crossings.size()) - 1;
  r.strouhal = r.cycles / (crossings.back() - crossings.front());
  double sum = 0, low = 1e300, high = -1e300, first_low = 1e300, first_high = -1e300;
  int samples = 0;
  for (size_t k = 0; k < h.time.size(); ++k) {
    if (h.time[k] < crossings.front() || h.time[k] > crossings.back()) continue;
    sum += h.drag[k];
    ++samples;
    low = std::min(low, h.lift[k]);
    high = std::max(high, h.lift[k]);
    if (h.time[k] <= crossings[1]) {
      first_low = std::min(first_low, h.lift[k]);
      first_high = std::max(first_high, h.lift[k]);
    }
  }
  r.mean_drag = sum / samples;
  r.lift_amplitude = 0.5 * (high - low);
  r.first_cycle_lift_amplitude = 0.5 * (first_high - first_low);
  return r;
}

}  // namespace fsidoe::ns2d::bench
