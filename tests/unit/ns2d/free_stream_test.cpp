// The free stream: uniform inflow west, convective outflow east, free-slip walls south and north. A
// uniform stream stays uniform to round-off; with a body in it the outflow equals the inflow to round-off
// every step and the velocity is divergence-free to the solver tolerance; the Poisson problem keeps its
// constant null space and a compatible right-hand side; the operators stay second order with these
// boundaries; one rank and two agree; a periodic x direction or a stream towards -x is refused.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "solver/fluid/ns2d/fractional_step.hpp"
#include "tests/unit/ns2d/fields.hpp"
#include "tests/unit/ns2d/orders.hpp"

namespace fsidoe::ns2d {
namespace {

using testing::kPi;

// A channel [x0, x0 + lx] x [y0, y0 + ly] of n x n/2 cells, origin off zero so that positions use it.
GridSpec channel(int nx, int ny, double lx, double ly, double u) {
  GridSpec s;
  s.nx = nx;
  s.ny = ny;
  s.lx = lx;
  s.ly = ly;
  s.x0 = -0.25 * lx;
  s.y0 = -0.5 * ly;
  s.free_stream = true;
  s.free_stream_u = u;
  return s;
}

// The outlet's velocity: its volume flux (sum of u hy) and its smallest and largest value, all ranks.
struct Outlet {
  double flux, lowest, highest;
};

Outlet outlet(const StaggeredGrid& grid, Vec velocity) {
  const DMDALocalInfo g = grid.owned();
  const PetscScalar*** a = nullptr;
  NS2D_CHECK(DMDAVecGetArrayDOFRead(grid.velocity_dm(), velocity, &a));
  double flux = 0, range[2] = {-1e300, -1e300};  // -lowest, highest
  if (g.xs + g.xm == g.mx) {
    for (PetscInt j = g.ys; j < g.ys + g.ym; ++j) {
      flux += a[j][g.mx - 1][0] * grid.hy();
      range[0] = std::max(range[0], -a[j][g.mx - 1][0]);
      range[1] = std::max(range[1], a[j][g.mx - 1][0]);
    }
  }
  NS2D_CHECK(DMDAVecRestoreArrayDOFRead(grid.velocity_dm(), velocity, &a));
  double total = 0, extremes[2] = {0, 0};
  MPI_Allreduce(&flux, &total, 1, MPI_DOUBLE, MPI_SUM, grid.comm());
  MPI_Allreduce(range, extremes, 2, MPI_DOUBLE, MPI_MAX, grid.comm());
  return {total, -extremes[0], extremes[1]};
}

// Markers on a circle of diameter d about (xc, yc), one per grid spacing of arc.
Markers circle(const StaggeredGrid& grid, double xc, double yc, double d, double& segment) {
  const int count = static_cast<int>(std::round(kPi * d / grid.hx()));
  segment = kPi * d / count;
  Markers markers;
  for (int k = 0; k < count; ++k) {
    const double t = 2 * kPi * k / count;
    markers.push_back({xc + 0.5 * d * std::cos(t), yc + 0.5 * d * std::sin(t)});
  }
  return markers;
}

class Ns2dUniformStream : public ::testing::TestWithParam<ConvectionScheme> {};

TEST_P(Ns2dUniformStream, StaysUniformToRoundOff) {
  const double u = 1.5;
  const StaggeredGrid grid(PETSC_COMM_WORLD, channel(24, 16, 3, 2, u));
  FractionalStep solver(grid, 0.01, 0.4 * grid.hx() / u, GetParam());
  const auto uniform = [u](int c, double, double) { return c == 0 ? u : 0.0; };
  EXPECT_EQ(testing::max_error(grid, solver.velocity(), uniform), 0.0);  // the start
  for (int k = 0; k < 20; ++k) solver.step();
  EXPECT_LE(testing::max_error(grid, solver.velocity(), uniform), 1e-13);
  PetscReal pressure = 0;
  NS2D_CHECK(VecNorm(solver.pressure(), NORM_INFINITY, &pressure));
  EXPECT_LE(pressure, 1e-13);
}

INSTANTIATE_TEST_SUITE_P(Schemes, Ns2dUniformStream,
                         ::testing::Values(ConvectionScheme::central, ConvectionScheme::quick));

// A cylinder of markers perturbs the stream: the outlet's convective condition changes the outflow each
// step, its correction makes it the inflow again, and the projection makes the field divergence-free.
TEST(Ns2dFreeStream, OutflowEqualsInflowAndTheFlowIsDivergenceFree) {
  const double u = 1;
  const StaggeredGrid grid(PETSC_COMM_WORLD, channel(48, 24, 8, 4, u));
  const double dt = 0.4 * grid.hx();
  FractionalStep solver(grid, 0.05, dt, ConvectionScheme::quick);  // Re 20 on the diameter
  double segment = 0;
  const Markers markers = circle(grid, 0, 0, 1, segment);
  solver.set_immersed_boundary(markers, segment);
  NS2D_CHECK(KSPSetTolerances(solver.poisson_solver(), 1e-12, 1e-50, PETSC_DEFAULT, PETSC_DEFAULT));
  OwnedVec divergence;
  NS2D_CHECK(DMCreateGlobalVector(grid.pressure_dm(), divergence.out()));
  const double inflow = u * grid.spec().ly;
  double worst_balance = 0, worst_divergence = 0;
  for (int k = 0; k < 30; ++k) {
    solver.step();
    worst_balance = std::max(worst_balance, std::abs(outlet(grid, solver.velocity()).flux - inflow));
    solver.divergence(solver.velocity(), divergence);
    PetscReal largest = 0;
    NS2D_CHECK(VecNorm(divergence, NORM_INFINITY, &largest));
    worst_divergence = std::max(worst_divergence, largest);
  }
  // The cylinder's blockage has reshaped the outlet's profile, not its flux.
  const Outlet end = outlet(grid, solver.velocity());
  NS2D_CHECK(PetscPrintf(PETSC_COMM_WORLD,
                         "free stream past a cylinder, t = %.2f: |outflow - inflow| <= %.1e, outlet u in "
                         "[%.4f, %.4f], |div u| <= %.1e\n",
                         solver.time(), worst_balance, end.lowest, end.highest, worst_divergence));
  EXPECT_LE(worst_balance, 1e-13 * inflow);
  EXPECT_GE(end.highest - end.lowest, 1e-3);
  EXPECT_LE(worst_divergence, 1e-8);
}

// Every boundary prescribes the normal velocity: the pressure has Neumann conditions all round, D G keeps
// the constants as its null space, and the divergence of any field whose outflow equals the inflow sums
// to zero over the cells (the Poisson right-hand side is compatible).
TEST(Ns2dFreeStream, PoissonProblemKeepsTheConstantNullSpaceAndIsCompatible) {
  const StaggeredGrid grid(PETSC_COMM_WORLD, channel(20, 12, 2, 1, 0.7));
  FractionalStep solver(grid, 0.01, 0.01);
  Mat poisson = nullptr;
  NS2D_CHECK(KSPGetOperators(solver.poisson_solver(), &poisson, nullptr));
  MatNullSpace null_space = nullptr;
  NS2D_CHECK(MatGetNullSpace(poisson, &null_space));
  ASSERT_NE(null_space, nullptr);
  PetscBool is_null = PETSC_FALSE;
  NS2D_CHECK(MatNullSpaceTest(null_space, poisson, &is_null));
  EXPECT_TRUE(is_null);
  // u = 0.7 + a wave that carries no net flux through the outlet (sin over whole periods of y), v any.
  const double ly = grid.spec().ly, y0 = grid.spec().y0;
  const OwnedVec u = testing::velocity_vector(grid, [&](int c, double x, double y) {
    return c == 0 ? 0.7 + 0.3 * std::sin(2 * kPi * (y - y0) / ly) * (1 + x) : std::cos(3 * x) * y * y;
  });
  OwnedVec divergence;
  NS2D_CHECK(DMCreateGlobalVector(grid.pressure_dm(), divergence.out()));
  solver.divergence(u, divergence);
  PetscScalar sum = 0;
  PetscReal largest = 0;
  NS2D_CHECK(VecSum(divergence, &sum));
  NS2D_CHECK(VecNorm(divergence, NORM_INFINITY, &largest));
  EXPECT_GT(largest, 0.1);  // not divergence-free, yet compatible
  EXPECT_LE(std::abs(sum), 1e-12 * largest * 240);
}

// u = U + sin x cos(pi y), v = sin x sin(pi y) on [0, pi/2] x [0, 1] meets every free-stream condition
// with all the odd derivatives across the boundaries zero (u = U and v = 0 at the inlet, du/dy = v = 0
// on the walls, dv/dx = 0 at the outlet), so that the ghosts' reflections and copies are second order:
// the Laplacian and central convection converge at order 2 in the max norm.
TEST(Ns2dFreeStream, LaplacianAndConvectionAreSecondOrderWithTheseBoundaries) {
  const double u0 = 1;
  const auto field = [u0](int c, double x, double y) {
    return c == 0 ? u0 + std::sin(x) * std::cos(kPi * y) : std::sin(x) * std::sin(kPi * y);
  };
  const auto laplacian = [&](int c, double x, double y) {
    return -(1 + kPi * kPi) * (field(c, x, y) - (c == 0 ? u0 : 0));
  };
  const auto convection = [&](int c, double x, double y) {
    const double s = std::sin(x), co = std::cos(x), C = std::cos(kPi * y), S = std::sin(kPi * y);
    const double u = u0 + s * C;
    return c == 0 ? 2 * u * co * C - kPi * s * s * S * S + kPi * u * s * C
                  : co * s * C * S + u * co * S + 2 * kPi * s * s * S * C;
  };
  std::vector<double> errors[2];
  for (int n : {16, 32, 64}) {
    GridSpec s = channel(n, n, kPi / 2, 1, u0);
    s.x0 = s.y0 = 0;
    const StaggeredGrid grid(PETSC_COMM_WORLD, s);
    // The outlet's rows are zero in both operators.
    const auto off_outlet = [&grid](const testing::VelocityField& f) {
      return [&grid, f](int c, double x, double y) {
        return c == 0 && x > grid.spec().lx - 0.5 * grid.hx() ? 0.0 : f(c, x, y);
      };
    };
    const OwnedVec v = testing::velocity_vector(grid, field);
    OwnedVec walls, result;
    NS2D_CHECK(DMCreateGlobalVector(grid.velocity_dm(), result.out()));
    const OwnedMat L = create_laplacian(grid, walls);
    NS2D_CHECK(MatMultAdd(L, v, walls, result));
    errors[0].push_back(testing::max_error(grid, result, off_outlet(laplacian)));
    const OwnedMat N = create_convection(grid, ConvectionScheme::central);
    NS2D_CHECK(MatMult(N, v, result));
    errors[1].push_back(testing::max_error(grid, result, off_outlet(convection)));
  }
  testing::expect_order(errors[0], 1.9, "free-stream Laplacian");
  testing::expect_order(errors[1], 1.9, "free-stream convection");
}

TEST(Ns2dFreeStream, OneAndTwoRanksAgree) {
  const GridSpec s = channel(40, 20, 8, 4, 1);
  const StaggeredGrid split(PETSC_COMM_WORLD, s), whole(PETSC_COMM_SELF, s);
  const double dt = 0.4 * split.hx();
  FractionalStep a(split, 0.05, dt, ConvectionScheme::quick), b(whole, 0.05, dt, ConvectionScheme::quick);
  double segment = 0;
  const Markers markers = circle(split, 0, 0.1, 1, segment);  // off the axis: a lift
  for (FractionalStep* solver : {&a, &b}) {
    solver->set_immersed_boundary(markers, segment);
    NS2D_CHECK(KSPSetTolerances(solver->poisson_solver(), 1e-12, 1e-50, PETSC_DEFAULT, PETSC_DEFAULT));
  }
  for (int k = 0; k < 10; ++k) {
    a.step();
    b.step();
  }
  const double velocity = testing::max_difference(split, a.velocity(), whole, b.velocity(), true);
  NS2D_CHECK(PetscPrintf(PETSC_COMM_WORLD, "free stream, 1 vs 2 ranks after 10 steps: %.1e\n", velocity));
  EXPECT_LE(velocity, 1e-10);
}

// A cylinder spinning counter-clockwise in the stream (surface speed U/2) is pushed towards -y (Magnus):
// the markers' forces, summed per component through their vectors' stride of 2, give that lift.
TEST(Ns2dFreeStream, SpinningCylinderFeelsALift) {
  const StaggeredGrid grid(PETSC_COMM_WORLD, channel(48, 24, 8, 4, 1));
  FractionalStep solver(grid, 0.05, 0.4 * grid.hx(), ConvectionScheme::quick);
  double segment = 0;
  const Markers markers = circle(grid, 0, 0, 1, segment);
  solver.set_immersed_boundary(markers, segment);
  PetscInt block = 0, low = 0, high = 0;
  NS2D_CHECK(VecGetBlockSize(solver.marker_force(), &block));
  EXPECT_EQ(block, 2);
  NS2D_CHECK(VecGetOwnershipRange(solver.marker_velocity(), &low, &high));
  PetscScalar* a = nullptr;
  NS2D_CHECK(VecGetArray(solver.marker_velocity(), &a));
  for (PetscInt row = low; row < high; ++row)  // 0.5 (-y, x) / r, r = 1/2
    a[row - low] = row % 2 == 0 ? -markers[row / 2][1] : markers[row / 2][0];
  NS2D_CHECK(VecRestoreArray(solver.marker_velocity(), &a));
  for (int k = 0; k < 30; ++k) solver.step();
  PetscScalar force[2] = {0, 0};
  NS2D_CHECK(VecStrideSumAll(solver.marker_force(), force));
  const double drag = -2 * force[0] * solver.marker_volume(), lift = -2 * force[1] * solver.marker_volume();
  NS2D_CHECK(PetscPrintf(PETSC_COMM_WORLD, "spinning cylinder, Re 20, t = %.2f: C_D %.3f, C_L %.3f\n",
                         solver.time(), drag, lift));
  EXPECT_GT(drag, 1);
  EXPECT_LT(lift, -0.5);
}

TEST(Ns2dFreeStream, RefusesAPeriodicStreamwiseDirectionAndABackwardStream) {
  GridSpec s = channel(8, 8, 1, 1, 1);
  s.periodic_x = true;
  try {
    StaggeredGrid grid(PETSC_COMM_WORLD, s);
    FAIL() << "periodic free stream";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "ns2d grid: a free stream needs a non-periodic x direction");
  }
  s.periodic_x = false;
  s.free_stream_u = 0;
  try {
    StaggeredGrid grid(PETSC_COMM_WORLD, s);
    FAIL() << "free stream at rest";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "ns2d grid: the free stream must flow towards +x (free_stream_u > 0)");
  }
}

}  // namespace
}  // namespace fsidoe::ns2d
