// The free-stream immersed boundary's forces in the default suite: flow past a circular cylinder at
// Re = 100 (bench/ns2d/cylinder_flow.hpp's set-up: a 30 D x 30 D domain, uniform cells over the box
// [-1.5 D, 4 D] x [-1.5 D, 1.5 D] about the body, stretched by 5 % a cell outside), coarse and short: D/h =
// 10 (134 x 114 cells) to t U / D = 45, 1500 steps, about 20 s on one core.
//
// The markers sit on a circle 0.3 h inside the surface, one grid spacing apart: the regularized delta
// function spreads each marker's force over 3 h, half of it outside the circle, so markers on the
// surface itself make the body look thicker than it is (Breugem 2012, J. Comput. Phys. 231; at D/h = 20
// the mean C_D is 1.428 with the markers on the surface, 1.383 retracted by 0.3 h).
//
// The windows: mean C_D within 1.30-1.50, around the published spread from Liu, Zheng & Sung (1998,
// J. Comput. Phys. 139) 1.35 to Lai & Peskin (2000, J. Comput. Phys. 160) 1.447, widened by 0.05 each way
// for this grid (measured 1.372 here, 1.383 at D/h = 20 to t = 100) and for its two lift cycles of
// averaging; the Strouhal number within 0.155-0.180 around the published 0.164-0.165 (measured 0.167,
// 0.170 at D/h = 20), and the lift's amplitude within 0.25-0.40 around the published 0.33-0.34
// (measured 0.313): the wake sheds, at the right rate, with the right force.
#include <gtest/gtest.h>

#include "bench/ns2d/cylinder_flow.hpp"

namespace fsidoe::ns2d {
namespace {

TEST(Ns2dCylinder, ShortCoarseRunAtReynolds100) {
  bench::CylinderSetup setup;
  setup.cells_per_diameter = 10;
  // The spin that breaks the symmetry stops at t = 3; the wake sheds saturated from t ~ 20 on.
  setup.end = 45;
  setup.average_from = 25;
  const bench::CylinderHistory history = bench::run_cylinder(PETSC_COMM_WORLD, setup);
  const bench::CylinderForces f = bench::analyse(history, setup.average_from);
  NS2D_CHECK(PetscPrintf(
      PETSC_COMM_WORLD,
      "cylinder Re 100, D/h 10, %d x %d cells, %.0f s: St %.4f, mean C_D %.4f, C_L amplitude "
      "%.4f, %d cycles\n",
      history.nx, history.ny, history.wall_seconds, f.strouhal, f.mean_drag, f.lift_amplitude, f.cycles));
  EXPECT_GE(f.cycles, 2);
  EXPECT_GE(f.mean_drag, 1.30);
  EXPECT_LE(f.mean_drag, 1.50);
  EXPECT_GE(f.strouhal, 0.155);
  EXPECT_LE(f.strouhal, 0.180);
  EXPECT_GE(f.lift_amplitude, 0.25);
  EXPECT_LE(f.lift_amplitude, 0.40);
}

}  // namespace
}  // namespace fsidoe::ns2d
