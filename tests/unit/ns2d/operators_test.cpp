// The staggered-grid operators: exact where the stencil is, second order on smooth fields (periodic and
// walled), D = -G^T and D G the 5-point pressure Laplacian, and the same numbers on one rank and two.
#include "solver/fluid/ns2d/operators/operators.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "tests/unit/ns2d/fields.hpp"
#include "tests/unit/ns2d/orders.hpp"

namespace fsidoe::ns2d {
namespace {

using testing::apply;
using testing::expect_order;

using testing::kPi;
using testing::max_error;
using testing::periodic_box;
using testing::pressure_vector;
using testing::velocity_vector;

GridSpec unit_cavity(int n) {
  GridSpec s;
  s.nx = s.ny = n;
  return s;
}

TEST(Ns2dOperators, GradientIsExactOnLinearPressure) {
  GridSpec s = unit_cavity(12);
  s.lx = 2;
  s.ny = 7;
  const StaggeredGrid grid(PETSC_COMM_WORLD, s);
  const OwnedMat G = create_gradient(grid);
  const OwnedVec p = pressure_vector(grid, [](double x, double y) { return 3 * x - 2 * y; });
  const OwnedVec gp = apply(G, p, grid.velocity_dm());
  EXPECT_LE(max_error(grid, gp, [](int c, double, double) { return c == 0 ? 3.0 : -2.0; }), 1e-12);
}

TEST(Ns2dOperators, DivergenceIsMinusTransposedGradient) {
  for (const GridSpec& s : {periodic_box(9), unit_cavity(10)}) {
    const StaggeredGrid grid(PETSC_COMM_WORLD, s);
    OwnedVec inflow;
    const OwnedMat G = create_gradient(grid), D = create_divergence(grid, inflow);
    OwnedMat GT;
    NS2D_CHECK(MatTranspose(G, MAT_INITIAL_MATRIX, GT.out()));
    NS2D_CHECK(MatAXPY(GT, 1, D, DIFFERENT_NONZERO_PATTERN));
    PetscReal norm = 0;
    NS2D_CHECK(MatNorm(GT, NORM_INFINITY, &norm));
    EXPECT_LE(norm, 1e-12);
  }
}

// D G on a cell-centred field is the 5-point Laplacian with a zero normal gradient at walls.
TEST(Ns2dOperators, DivergenceOfGradientIsThePressureLaplacian) {
  for (const GridSpec& s : {periodic_box(12), unit_cavity(11)}) {
    const StaggeredGrid grid(PETSC_COMM_WORLD, s);
    OwnedVec inflow;
    const OwnedMat G = create_gradient(grid), D = create_divergence(grid, inflow);
    OwnedMat P;
    NS2D_CHECK(MatMatMult(D, G, MAT_INITIAL_MATRIX, PETSC_DEFAULT, P.out()));
    const auto f = [](double x, double y) { return std::sin(x + 0.3) * std::cos(2 * y) + x * y; };
    const OwnedVec p = pressure_vector(grid, f);
    const OwnedVec lp = apply(P, p, grid.pressure_dm());
    const double hx = grid.hx(), hy = grid.hy();
    const int nx = s.nx, ny = s.ny;
    // The 5-point stencil on the sampled f, neighbours across a wall left out.
    const auto five_point = [&](double x, double y) {
      const int i = static_cast<int>(std::floor(x / hx)), j = static_cast<int>(std::floor(y / hy));
      double sum = 0;
      if (s.periodic_x || i > 0) sum += (f(x - hx, y) - f(x, y)) / (hx * hx);
      if (s.periodic_x || i < nx - 1) sum += (f(x + hx, y) - f(x, y)) / (hx * hx);
      if (s.periodic_y || j > 0) sum += (f(x, y - hy) - f(x, y)) / (hy * hy);
      if (s.periodic_y || j < ny - 1) sum += (f(x, y + hy) - f(x, y)) / (hy * hy);
      return sum;
    };
    // f is not periodic in a periodic box, so there the wrap-around neighbour differs from f(x +- h):
    // compare the periodic box on a periodic field instead.
    if (s.periodic_x) {
      const auto g = [](double x, double y) { return std::sin(x + 0.3) * std::cos(2 * y); };
      const OwnedVec q = pressure_vector(grid, g);
      const OwnedVec lq = apply(P, q, grid.pressure_dm());
      const double exact_factor = 2 * (std::cos(hx) - 1) / (hx * hx) + 2 * (std::cos(2 * hy) - 1) / (hy * hy);
      EXPECT_LE(max_error(grid, lq, [&](double x, double y) { return exact_factor * g(x, y); }), 1e-11);
    } else {
      EXPECT_LE(max_error(grid, lp, five_point), 1e-9);
    }
  }
}

TEST(Ns2dOperators, LaplacianIsSecondOrderOnPeriodicAndWalledGrids) {
  std::vector<double> periodic, walled;
  for (int n : {16, 32, 64}) {
    {
      const StaggeredGrid grid(PETSC_COMM_WORLD, periodic_box(n));
      OwnedVec walls;
      const OwnedMat L = create_laplacian(grid, walls);
      const auto f = [](int c, double x, double y) {
        return c == 0 ? std::sin(x) * std::cos(2 * y) : std::cos(3 * x + y);
      };
      const OwnedVec lu = apply(L, velocity_vector(grid, f), grid.velocity_dm());
      periodic.push_back(
          max_error(grid, lu, [&](int c, double x, double y) { return (c == 0 ? -5 : -10) * f(c, x, y); }));
    }
    {
      const StaggeredGrid grid(PETSC_COMM_WORLD, unit_cavity(n));
      OwnedVec walls;
      const OwnedMat L = create_laplacian(grid, walls);
      const auto f = [](int c, double x, double y) {
        return (c + 1) * std::sin(kPi * x) * std::sin(kPi * y);
      };
      const OwnedVec lu = apply(L, velocity_vector(grid, f), grid.velocity_dm());
      walled.push_back(
          max_error(grid, lu, [&](int c, double x, double y) { return -2 * kPi * kPi * f(c, x, y); }));
    }
  }
  expect_order(periodic, 1.9, "Laplacian, periodic");
  expect_order(walled, 1.9, "Laplacian, walls");
}

// Couette flows, u = 1.5 y between a still south wall and a north wall moving at 1.5 (periodic in x),
// and v = -0.5 between two walls moving at -0.5 (periodic in y): L u + wall terms = 0 exactly.
TEST(Ns2dOperators, LaplacianCarriesTheWallVelocities) {
  GridSpec channel = unit_cavity(10);
  channel.ny = 13;
  channel.periodic_x = true;
  channel.walls.north_u = 1.5;
  GridSpec sliding = unit_cavity(11);
  sliding.periodic_y = true;
  sliding.walls.west_v = sliding.walls.east_v = -0.5;
  for (const GridSpec& s : {channel, sliding}) {
    const StaggeredGrid grid(PETSC_COMM_WORLD, s);
    OwnedVec walls;
    const OwnedMat L = create_laplacian(grid, walls);
    const auto f = [&](int c, double, double y) { return c == 0 ? s.walls.north_u * y : s.walls.west_v; };
    const OwnedVec lu = apply(L, velocity_vector(grid, f), grid.velocity_dm());
    NS2D_CHECK(VecAXPY(lu, 1, walls));
    EXPECT_LE(max_error(grid, lu, [](int, double, double) { return 0.0; }), 1e-10);
  }
}

class Ns2dConvection : public ::testing::TestWithParam<ConvectionScheme> {};

TEST_P(Ns2dConvection, IsSecondOrderOnPeriodicAndWalledGrids) {
  std::vector<double> periodic, walled;
  for (int n : {16, 32, 64}) {
    {
      // Taylor-Green: (u . grad) u = (sin 2x, sin 2y) / 2.
      const StaggeredGrid grid(PETSC_COMM_WORLD, periodic_box(n));
      const OwnedMat N = create_convection(grid, GetParam());
      const auto f = [](int c, double x, double y) {
        return c == 0 ? std::sin(x) * std::cos(y) : -std::cos(x) * std::sin(y);
      };
      const OwnedVec nu = apply(N, velocity_vector(grid, f), grid.velocity_dm());
      periodic.push_back(max_error(
          grid, nu, [](int c, double x, double y) { return 0.5 * std::sin(2 * (c == 0 ? x : y)); }));
    }
    {
      // u = s, v = 2 s with s = sin(pi x) sin(pi y), zero on the walls: div(u u) = (1, 2) 2 s (s_x + 2 s_y).
      const StaggeredGrid grid(PETSC_COMM_WORLD, unit_cavity(n));
      const OwnedMat N = create_convection(grid, GetParam());
      const auto s = [](double x, double y) { return std::sin(kPi * x) * std::sin(kPi * y); };
      const OwnedVec nu =
          apply(N, velocity_vector(grid, [&](int c, double x, double y) { return (c + 1) * s(x, y); }),
                grid.velocity_dm());
      walled.push_back(max_error(grid, nu, [&](int c, double x, double y) {
        return (c + 1) * 2 * s(x, y) * kPi *
               (std::cos(kPi * x) * std::sin(kPi * y) + 2 * std::sin(kPi * x) * std::cos(kPi * y));
      }));
    }
  }
  expect_order(periodic, 1.9, "convection, periodic");
  expect_order(walled, 1.9, "convection, walls");
}

INSTANTIATE_TEST_SUITE_P(Schemes, Ns2dConvection,
                         ::testing::Values(ConvectionScheme::central, ConvectionScheme::quick));

// Every operator on PETSC_COMM_WORLD (two ranks) against the same operator on a one-rank copy.
TEST(Ns2dOperators, OneAndTwoRanksGiveTheSameResult) {
  for (GridSpec s : {periodic_box(20), unit_cavity(17)}) {
    s.walls.north_u = 1;
    const StaggeredGrid split(PETSC_COMM_WORLD, s), whole(PETSC_COMM_SELF, s);
    const auto f = [](int c, double x, double y) { return std::sin(x + c) * std::cos(2 * y - c) + x * y; };
    const auto g = [](double x, double y) { return std::cos(x) * std::sin(y) + y; };
    const OwnedVec us = velocity_vector(split, f), uw = velocity_vector(whole, f);
    const OwnedVec ps = pressure_vector(split, g), pw = pressure_vector(whole, g);
    OwnedVec walls_s, walls_w;
    const OwnedMat Ls = create_laplacian(split, walls_s), Lw = create_laplacian(whole, walls_w);
    const OwnedMat Gs = create_gradient(split), Gw = create_gradient(whole);
    OwnedVec inflow_s, inflow_w;
    const OwnedMat Ds = create_divergence(split, inflow_s), Dw = create_divergence(whole, inflow_w);
    const OwnedMat Ns = create_convection(split, ConvectionScheme::quick),
                   Nw = create_convection(whole, ConvectionScheme::quick);
    using testing::max_difference;
    const double scale = 1 / (split.hx() * split.hx());
    EXPECT_LE(max_difference(split, apply(Ls, us, split.velocity_dm()), whole,
                             apply(Lw, uw, whole.velocity_dm()), true),
              1e-13 * scale);
    EXPECT_LE(max_difference(split, walls_s, whole, walls_w, true), 1e-13 * scale);
    EXPECT_LE(max_difference(split, apply(Gs, ps, split.velocity_dm()), whole,
                             apply(Gw, pw, whole.velocity_dm()), true),
              1e-13 * scale);
    EXPECT_LE(max_difference(split, apply(Ds, us, split.pressure_dm()), whole,
                             apply(Dw, uw, whole.pressure_dm()), false),
              1e-13 * scale);
    EXPECT_LE(max_difference(split, apply(Ns, us, split.velocity_dm()), whole,
                             apply(Nw, uw, whole.velocity_dm()), true),
              1e-13 * scale);
  }
}

TEST(Ns2dImmersedBoundary, RomaDeltaShiftsSumToOneWithZeroFirstMoment) {
  for (double r : {0.0, 0.1, 0.25, 0.37, 0.5}) {
    double sum = 0, moment = 0, square = 0;
    for (int k = -3; k <= 3; ++k) {
      const double phi = roma_delta(r - k);
      sum += phi;
      moment += (r - k) * phi;
      square += phi * phi;
    }
    EXPECT_NEAR(sum, 1, 1e-14) << r;
    EXPECT_NEAR(moment, 0, 1e-14) << r;
    // Roma et al.'s third condition: the sum of squares is 1/2 for every shift.
    EXPECT_NEAR(square, 0.5, 1e-14) << r;
  }
  EXPECT_EQ(roma_delta(1.5), 0);
  EXPECT_EQ(roma_delta(-2), 0);
}

// Markers on a circle of radius 0.2 about (0.47, 0.52), one every ~h.
Markers circle(int count) {
  Markers markers;
  for (int k = 0; k < count; ++k) {
    const double t = 2 * kPi * k / count;
    markers.push_back({0.47 + 0.2 * std::cos(t), 0.52 + 0.2 * std::sin(t)});
  }
  return markers;
}

// The marker values of E u against f at the markers, over the rows this rank owns.
double marker_error(const StaggeredGrid& grid, Mat E, Vec u, const Markers& markers,
                    const testing::VelocityField& f) {
  OwnedVec at_markers;
  NS2D_CHECK(MatCreateVecs(E, nullptr, at_markers.out()));
  NS2D_CHECK(MatMult(E, u, at_markers));
  PetscInt first = 0, last = 0;
  NS2D_CHECK(VecGetOwnershipRange(at_markers, &first, &last));
  const PetscScalar* values = nullptr;
  NS2D_CHECK(VecGetArrayRead(at_markers, &values));
  double worst = 0;
  for (PetscInt row = first; row < last; ++row) {
    const auto& m = markers[row / 2];
    worst = std::max(worst, std::abs(values[row - first] - f(static_cast<int>(row % 2), m[0], m[1])));
  }
  NS2D_CHECK(VecRestoreArrayRead(at_markers, &values));
  return testing::global_max(grid, worst);
}

TEST(Ns2dImmersedBoundary, InterpolationIsExactOnLinearFieldsAndSecondOrder) {
  const auto linear = [](int c, double x, double y) { return c == 0 ? 2 + 3 * x - y : -1 + x + 4 * y; };
  const auto smooth = [](int c, double x, double y) { return std::sin(2 * x + c) * std::cos(3 * y); };
  std::vector<double> errors;
  for (int n : {32, 64, 128}) {
    const StaggeredGrid grid(PETSC_COMM_WORLD, unit_cavity(n));
    const Markers markers = circle(static_cast<int>(2 * kPi * 0.2 * n));
    const OwnedMat E = create_interpolation(grid, markers);
    EXPECT_LE(marker_error(grid, E, velocity_vector(grid, linear), markers, linear), 1e-12);
    errors.push_back(marker_error(grid, E, velocity_vector(grid, smooth), markers, smooth));
  }
  expect_order(errors, 1.9, "delta interpolation");
}

// Spreading keeps the total force: sum over faces of (H F) hx hy = sum over markers of F dV, on a
// periodic box where the markers may straddle the boundary.
TEST(Ns2dImmersedBoundary, SpreadingKeepsTheTotalForce) {
  const StaggeredGrid grid(PETSC_COMM_WORLD, periodic_box(40));
  Markers markers = circle(50);
  for (auto& m : markers) m = {m[0] * 2 * kPi - 2.9, m[1] * 2 * kPi - 3.2};  // across x = 0 and y = 0
  const double volume = 0.04 * grid.hx();
  const OwnedMat H = create_spreading(grid, markers, volume);
  OwnedVec forces, density;
  NS2D_CHECK(MatCreateVecs(H, forces.out(), density.out()));
  PetscInt first = 0, last = 0;
  NS2D_CHECK(VecGetOwnershipRange(forces, &first, &last));
  for (PetscInt row = first; row < last; ++row)
    NS2D_CHECK(VecSetValue(forces, row, row % 2 == 0 ? 1.0 + 0.01 * row : -0.5, INSERT_VALUES));
  NS2D_CHECK(VecAssemblyBegin(forces));
  NS2D_CHECK(VecAssemblyEnd(forces));
  NS2D_CHECK(MatMult(H, forces, density));
  // Component sums: strided sums over (u, v) pairs of both vectors.
  PetscScalar marker_sums[2] = {0, 0}, grid_sums[2] = {0, 0};
  NS2D_CHECK(VecStrideSumAll(forces, marker_sums));
  NS2D_CHECK(VecStrideSumAll(density, grid_sums));
  for (int c = 0; c < 2; ++c)
    EXPECT_NEAR(grid_sums[c] * grid.hx() * grid.hy(), marker_sums[c] * volume, 1e-12) << c;
}

TEST(Ns2dImmersedBoundary, OneAndTwoRanksInterpolateAlike) {
  const GridSpec s = unit_cavity(30);
  const StaggeredGrid split(PETSC_COMM_WORLD, s), whole(PETSC_COMM_SELF, s);
  const Markers markers = circle(37);
  const auto f = [](int c, double x, double y) { return std::sin(2 * x + c) * std::cos(3 * y); };
  const OwnedMat Es = create_interpolation(split, markers), Ew = create_interpolation(whole, markers);
  OwnedVec as, aw;
  NS2D_CHECK(MatCreateVecs(Es, nullptr, as.out()));
  NS2D_CHECK(MatCreateVecs(Ew, nullptr, aw.out()));
  NS2D_CHECK(MatMult(Es, velocity_vector(split, f), as));
  NS2D_CHECK(MatMult(Ew, velocity_vector(whole, f), aw));
  PetscInt first = 0, last = 0;
  NS2D_CHECK(VecGetOwnershipRange(as, &first, &last));
  const PetscScalar *a = nullptr, *b = nullptr;
  NS2D_CHECK(VecGetArrayRead(as, &a));
  NS2D_CHECK(VecGetArrayRead(aw, &b));
  double worst = 0;
  for (PetscInt row = first; row < last; ++row) worst = std::max(worst, std::abs(a[row - first] - b[row]));
  NS2D_CHECK(VecRestoreArrayRead(aw, &b));
  NS2D_CHECK(VecRestoreArrayRead(as, &a));
  EXPECT_LE(testing::global_max(split, worst), 1e-14);
}

TEST(Ns2dImmersedBoundary, RefusesMarkersNearAWall) {
  const StaggeredGrid grid(PETSC_COMM_WORLD, unit_cavity(20));
  EXPECT_THROW(create_interpolation(grid, {{0.5, 0.05}}), std::invalid_argument);
}

}  // namespace
}  // namespace fsidoe::ns2d
