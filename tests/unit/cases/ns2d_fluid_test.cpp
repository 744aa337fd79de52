// The Navier–Stokes fluid as the case's fluid model: loads on prescribed bodies against theory and the
// panel method, and in the coupled case. Runs under mpirun -np 2 (PETSc main of tests/unit/ns2d).
#include "cases/ns2d_fluid.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

namespace fsidoe::cases {
namespace {

constexpr double kPi = 3.14159265358979323846;

io::Ns2dConfig box(int cells_per_chord, double x_min, double x_max, double half_height) {
  io::Ns2dConfig c;
  c.cells_per_chord = cells_per_chord;
  c.x_min = x_min;
  c.x_max = x_max;
  c.y_min = -half_height;
  c.y_max = half_height;
  c.panels = 20;
  c.petsc_options = "-ns2d_pc_type hypre";
  return c;
}

// A rigid flat plate from x = 0 to 1 at incidence `alpha` (nose up), plunging by y = h.
fluid::CamberLine rigid_plate(int panels, double alpha, double h, double h_dot) {
  fluid::CamberLine line;
  line.x.resize(panels + 1);
  line.y.resize(panels + 1);
  for (int i = 0; i <= panels; ++i) {
    const double s = static_cast<double>(i) / panels;
    line.x[i] = s * std::cos(alpha);
    line.y[i] = h - s * std::sin(alpha);
  }
  line.vx = Eigen::VectorXd::Zero(panels + 1);
  line.vy = Eigen::VectorXd::Constant(panels + 1, h_dot);
  return line;
}

// In still fluid the force on a plate accelerated normal to itself is, at small amplitude, its added
// mass π ρ (c/2)² times the acceleration: F_y = (π/4) ω² h_a cos ωt for h = h_a cos ωt.
TEST(Ns2dFluid, AddedMassOfAPlateOscillatingInStillFluid) {
  Ns2dFluidOptions o;
  o.config = box(32, -2, 3, 2.5);
  o.config.boundaries = io::Ns2dConfig::Boundaries::walls;
  o.Re = 1000;
  const double omega = 2 * kPi, h_a = 0.05;
  const int steps_per_cycle = 40;
  o.coupling_dt = 2 * kPi / omega / steps_per_cycle;
  o.velocity_scale = omega * h_a;
  Ns2dFluid fluid(o, PETSC_COMM_WORLD);
  double in_phase = 0, out_of_phase = 0;
  for (int n = 1; n <= 2 * steps_per_cycle; ++n) {
    const double t = n * o.coupling_dt;
    const fluid::Loads loads = fluid.solve(
        rigid_plate(o.config.panels, 0, h_a * std::cos(omega * t), -omega * h_a * std::sin(omega * t)),
        o.coupling_dt);
    fluid.advance();
    const double f_y = loads.fy.sum();
    if (n > steps_per_cycle) {
      in_phase += 2 * f_y * std::cos(omega * t) / steps_per_cycle;
      out_of_phase += 2 * f_y * std::sin(omega * t) / steps_per_cycle;
    }
  }
  const double added_mass = kPi / 4 * omega * omega * h_a;
  std::cout << "added-mass force amplitude " << in_phase << " (theory " << added_mass << "), out of phase "
            << out_of_phase << ", " << fluid.substeps() << " sub-steps\n";
  EXPECT_NEAR(in_phase / added_mass, 1.0, 0.1);
}

}  // namespace
}  // namespace fsidoe::cases
