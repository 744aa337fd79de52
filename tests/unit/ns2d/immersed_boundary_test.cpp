// Direct forcing in the time step: a fixed cylinder of markers in a periodic box of uniform flow. The
// box's momentum changes by exactly the markers' force, the markers' slip is a few per cent of the free
// stream, the body is dragged downstream, and one rank and two agree.
#include <gtest/gtest.h>

#include <cmath>

#include "solver/fluid/ns2d/fractional_step.hpp"
#include "tests/unit/ns2d/fields.hpp"

namespace fsidoe::ns2d {
namespace {

using testing::kPi;

constexpr double kBox = 4, kDiameter = 1;

// Markers on the cylinder, one per grid spacing of arc.
Markers cylinder(const StaggeredGrid& grid, double& segment) {
  const int count = static_cast<int>(std::round(kPi * kDiameter / grid.hx()));
  segment = kPi * kDiameter / count;
  Markers markers;
  for (int k = 0; k < count; ++k) {
    const double t = 2 * kPi * k / count;
    markers.push_back(
        {0.5 * kBox + 0.5 * kDiameter * std::cos(t), 0.5 * kBox + 0.5 * kDiameter * std::sin(t)});
  }
  return markers;
}

double momentum_x(const StaggeredGrid& grid, Vec velocity) {
  PetscScalar sums[2] = {0, 0};
  NS2D_CHECK(VecStrideSumAll(velocity, sums));
  return sums[0] * grid.hx() * grid.hy();
}

TEST(Ns2dImmersedBoundary, FixedCylinderInAUniformStream) {
  const StaggeredGrid grid(PETSC_COMM_WORLD, testing::periodic_box(64, kBox));
  double segment = 0;
  const Markers markers = cylinder(grid, segment);
  const double dt = 0.4 * grid.hx();      // CFL 0.4 in the unit stream
  FractionalStep solver(grid, 0.05, dt);  // Re 20 on the diameter
  solver.set_immersed_boundary(markers, segment);
  NS2D_CHECK(VecCopy(testing::velocity_vector(grid, [](int c, double, double) { return c == 0 ? 1.0 : 0.0; }),
                     solver.velocity()));
  const OwnedMat E = create_interpolation(grid, markers);
  OwnedVec slip;
  NS2D_CHECK(MatCreateVecs(E, nullptr, slip.out()));
  double worst_budget = 0;
  for (int k = 0; k < 40; ++k) {
    const double before = momentum_x(grid, solver.velocity());
    solver.step();
    // Convection, diffusion and the pressure gradient carry no net momentum in a periodic box: only the
    // markers' force changes it.
    PetscScalar forces[2] = {0, 0};
    NS2D_CHECK(VecStrideSumAll(solver.marker_force(), forces));
    const double change = momentum_x(grid, solver.velocity()) - before;
    worst_budget = std::max(worst_budget, std::abs(change - dt * forces[0] * solver.marker_volume()));
  }
  PetscScalar forces[2] = {0, 0};
  NS2D_CHECK(VecStrideSumAll(solver.marker_force(), forces));
  NS2D_CHECK(MatMult(E, solver.velocity(), slip));
  PetscReal largest_slip = 0;
  NS2D_CHECK(VecNorm(slip, NORM_INFINITY, &largest_slip));
  NS2D_CHECK(
      PetscPrintf(PETSC_COMM_WORLD,
                  "cylinder in a periodic stream, t = %.2f: momentum budget closes to %.1e, drag %.3f, "
                  "lift %.1e, largest slip %.3f\n",
                  solver.time(), worst_budget, -forces[0] * solver.marker_volume(),
                  -forces[1] * solver.marker_volume(), largest_slip));
  EXPECT_LE(worst_budget, 1e-9);
  EXPECT_GT(-forces[0], 0);
  EXPECT_LE(std::abs(forces[1] * solver.marker_volume()),
            1e-8);                // the flow is symmetric about the cylinder's axis
  EXPECT_LE(largest_slip, 0.05);  // 0.021 measured, 0.15 with a single forcing pass
}

TEST(Ns2dImmersedBoundary, OneAndTwoRanksForceAlike) {
  const GridSpec s = testing::periodic_box(32, kBox);
  const StaggeredGrid split(PETSC_COMM_WORLD, s), whole(PETSC_COMM_SELF, s);
  double segment = 0;
  const Markers markers = cylinder(split, segment);
  const double dt = 0.4 * split.hx();
  FractionalStep a(split, 0.05, dt), b(whole, 0.05, dt);
  const auto stream = [](int c, double, double) { return c == 0 ? 1.0 : 0.0; };
  for (auto [solver, grid] : {std::pair{&a, &split}, std::pair{&b, &whole}}) {
    solver->set_immersed_boundary(markers, segment);
    NS2D_CHECK(KSPSetTolerances(solver->poisson_solver(), 1e-12, 1e-50, PETSC_DEFAULT, PETSC_DEFAULT));
    NS2D_CHECK(VecCopy(testing::velocity_vector(*grid, stream), solver->velocity()));
  }
  for (int k = 0; k < 10; ++k) {
    a.step();
    b.step();
  }
  EXPECT_LE(testing::max_difference(split, a.velocity(), whole, b.velocity(), true), 1e-10);
}

}  // namespace
}  // namespace fsidoe::ns2d
