// The staggered-grid operators: exact where the stencil is, second order on smooth fields (periodic and
// walled), D = -G^T and D G the 5-point pressure Laplacian, and the same numbers on one rank and two.
#include "fluid/ns2d/operators/operators.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "fields.hpp"

namespace fsidoe::ns2d {
namespace {

using testing::kPi;
using testing::max_error;
using testing::pressure_vector;
using testing::velocity_vector;

GridSpec periodic_box(int n) {
  GridSpec s;
  s.nx = s.ny = n;
  s.lx = s.ly = 2 * kPi;
  s.periodic_x = s.periodic_y = true;
  return s;
}

GridSpec unit_cavity(int n) {
  GridSpec s;
  s.nx = s.ny = n;
  return s;
}

OwnedVec apply(Mat A, Vec x, DM range) {
  OwnedVec y;
  NS2D_CHECK(DMCreateGlobalVector(range, y.out()));
  NS2D_CHECK(MatMult(A, x, y));
  return y;
}

// Observed orders between successive grids, printed, each expected >= `at_least`.
void expect_order(const std::vector<double>& errors, double at_least, const char* what) {
  for (size_t k = 1; k < errors.size(); ++k) {
    const double order = std::log2(errors[k - 1] / errors[k]);
    PetscPrintf(PETSC_COMM_WORLD, "%s: error %.3e -> %.3e, order %.2f\n", what, errors[k - 1], errors[k],
                order);
    EXPECT_GE(order, at_least) << what;
  }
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
    const OwnedMat G = create_gradient(grid), D = create_divergence(grid);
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
    const OwnedMat G = create_gradient(grid), D = create_divergence(grid);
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
    const OwnedMat Ds = create_divergence(split), Dw = create_divergence(whole);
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

}  // namespace
}  // namespace fsidoe::ns2d
