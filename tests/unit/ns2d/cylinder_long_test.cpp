// Flow past a circular cylinder at Re = 100 in a stretched free stream with the immersed boundary
// (bench/ns2d/cylinder_flow.hpp, the bench's set-up: D/h = 20, 30 D x 30 D, markers 0.3 h inside the
// surface): the Strouhal number within 0.16-0.17 and the mean drag within 1.33-1.47, the published
// spread (Liu, Zheng & Sung 1998: 0.165, 1.35; Lai & Peskin 2000: 0.165, 1.447) with 0.02 to spare, and
// a saturated lift oscillation. Measured: St 0.1695, C_D 1.383, C_L amplitude 0.328 (with the markers on
// the surface C_D was 1.428: the regularized kernel thickens the body). The default suite has a coarse,
// short variant (cylinder_short_test.cpp).
// Long (3.5 min on 2 quiet cores): registered with -DFSIDOE_LONG_TESTS=ON only.
#include <gtest/gtest.h>

#include "bench/ns2d/cylinder_flow.hpp"

namespace fsidoe::ns2d {
namespace {

TEST(Ns2dCylinder, StrouhalAndDragAtReynolds100) {
  bench::CylinderSetup setup;
  setup.report_every = 25;
  const bench::CylinderHistory history = bench::run_cylinder(PETSC_COMM_WORLD, setup);
  const bench::CylinderForces f = bench::analyse(history, setup.average_from);
  NS2D_CHECK(PetscPrintf(PETSC_COMM_WORLD,
                         "cylinder Re 100, %d x %d cells, %.0f s: St %.4f, mean C_D %.4f, C_L amplitude %.4f "
                         "(first cycle %.4f), %d cycles\n",
                         history.nx, history.ny, history.wall_seconds, f.strouhal, f.mean_drag,
                         f.lift_amplitude, f.first_cycle_lift_amplitude, f.cycles));
  EXPECT_GE(f.cycles, 3);
  EXPECT_GE(f.strouhal, 0.16);
  EXPECT_LE(f.strouhal, 0.17);
  EXPECT_GE(f.mean_drag, 1.33);
  EXPECT_LE(f.mean_drag, 1.47);
  EXPECT_NEAR(f.lift_amplitude, f.first_cycle_lift_amplitude, 0.02 * f.lift_amplitude);
}

}  // namespace
}  // namespace fsidoe::ns2d
