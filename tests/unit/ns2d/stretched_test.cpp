// The stretched grid: uniform cells in a box, geometric growth outside it; the operators second order on
// a family of grids refined with the growth ratio's square root each halving (a smooth stretching),
// V_p D = -(V_u G)^T and V_u L symmetric, the Taylor-Green vortex in a free-slip box at order 2, one rank
// and two alike, and markers outside the box or a bad stretching refused with their messages.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "solver/fluid/ns2d/fractional_step.hpp"
#include "tests/unit/ns2d/fields.hpp"
#include "tests/unit/ns2d/orders.hpp"

namespace fsidoe::ns2d {
namespace {

using testing::apply;
using testing::expect_order;

using testing::kPi;
using testing::max_error;
using testing::pressure_vector;
using testing::velocity_vector;

// [0, 1]^2, uniform over [0.375, 0.625]^2 with 4 * 2^level cells across, the ratio 1.2^(2^-level).
GridSpec stretched_cavity(int level) {
  GridSpec s;
  const double h = 0.25 / (4 << level), ratio = std::pow(1.2, 1.0 / (1 << level));
  s.stretch_x = s.stretch_y = Stretching{h, 0.375, 0.625, ratio};
  return s;
}

TEST(Ns2dStretchedGrid, UniformInTheBoxGrowingOutsideEndingAtTheDomain) {
  const StaggeredGrid grid(PETSC_COMM_WORLD, stretched_cavity(1));
  const GridSpec& s = grid.spec();
  EXPECT_EQ(grid.box_last_x() - grid.box_first_x() + 1, 8);
  EXPECT_NEAR(grid.centre_x(grid.box_first_x()) - 0.5 * grid.hx(), 0.375, 1e-15);
  EXPECT_NEAR(grid.east_x(s.nx - 1), 1.0, 1e-14);
  EXPECT_NEAR(grid.east_x(-1), 0.0, 1e-14);
  const double ratio = std::pow(1.2, 0.5);
  for (int i = 0; i < s.nx; ++i) {
    if (i >= grid.box_first_x() && i <= grid.box_last_x()) {
      EXPECT_NEAR(grid.dx(i), grid.hx(), 1e-15);
    }
    if (i > 0) {
      const double growth = std::max(grid.dx(i) / grid.dx(i - 1), grid.dx(i - 1) / grid.dx(i));
      EXPECT_LE(growth, ratio * (1 + 1e-12)) << i;
    }
  }
  EXPECT_GT(grid.dx(0), 2 * grid.hx());  // it does stretch
  EXPECT_EQ(grid.dx(-1), grid.dx(0));    // a ghost mirrors its boundary cell
}

TEST(Ns2dStretchedGrid, OperatorsAreSecondOrder) {
  std::vector<double> gradient, divergence, laplacian, central, quick;
  // Zero normal velocity and odd about every wall (so that the ghosts' reflections are second order).
  const auto s = [](double x, double y) { return std::sin(kPi * x) * std::sin(kPi * y); };
  const auto f = [&](int c, double x, double y) { return (c + 1) * s(x, y); };
  const auto p = [](double x, double y) { return std::cos(2 * x + 0.3) * std::sin(3 * y); };
  for (int level : {0, 1, 2}) {
    const StaggeredGrid grid(PETSC_COMM_WORLD, stretched_cavity(level));
    const OwnedVec u = velocity_vector(grid, f);
    const OwnedMat G = create_gradient(grid);
    gradient.push_back(max_error(grid, apply(G, pressure_vector(grid, p), grid.velocity_dm()),
                                 [](int c, double x, double y) {
                                   return c == 0 ? -2 * std::sin(2 * x + 0.3) * std::sin(3 * y)
                                                 : 3 * std::cos(2 * x + 0.3) * std::cos(3 * y);
                                 }));
    OwnedVec inflow;
    const OwnedMat D = create_divergence(grid, inflow);
    divergence.push_back(max_error(grid, apply(D, u, grid.pressure_dm()), [](double x, double y) {
      return kPi * (std::cos(kPi * x) * std::sin(kPi * y) + 2 * std::sin(kPi * x) * std::cos(kPi * y));
    }));
    OwnedVec walls;
    const OwnedMat L = create_laplacian(grid, walls);
    laplacian.push_back(max_error(grid, apply(L, u, grid.velocity_dm()),
                                  [&](int c, double x, double y) { return -2 * kPi * kPi * f(c, x, y); }));
    for (auto [scheme, errors] :
         {std::pair{ConvectionScheme::central, &central}, {ConvectionScheme::quick, &quick}}) {
      const OwnedMat N = create_convection(grid, scheme);
      errors->push_back(max_error(grid, apply(N, u, grid.velocity_dm()), [&](int c, double x, double y) {
        return (c + 1) * 2 * s(x, y) * kPi *
               (std::cos(kPi * x) * std::sin(kPi * y) + 2 * std::sin(kPi * x) * std::cos(kPi * y));
      }));
    }
  }
  expect_order(gradient, 1.9, "stretched gradient");
  expect_order(divergence, 1.8, "stretched divergence");  // 1.85, 1.93: the box's edge, where widths kink
  expect_order(laplacian, 1.9, "stretched Laplacian");
  expect_order(central, 1.9, "stretched convection, central");
  expect_order(quick, 1.9, "stretched convection, QUICK");
}

// The finite-volume forms behind the symmetric systems the solver solves.
TEST(Ns2dStretchedGrid, ScaledDivergenceIsMinusTransposedScaledGradientAndScaledLaplacianSymmetric) {
  const StaggeredGrid grid(PETSC_COMM_WORLD, stretched_cavity(1));
  // The pressure gradient's faces span centre to centre across and a cell's width along; the viscous
  // term's the mean distances to the neighbours in both directions.
  OwnedVec faces, viscous_faces, cells;
  NS2D_CHECK(DMCreateGlobalVector(grid.velocity_dm(), faces.out()));
  NS2D_CHECK(DMCreateGlobalVector(grid.velocity_dm(), viscous_faces.out()));
  NS2D_CHECK(DMCreateGlobalVector(grid.pressure_dm(), cells.out()));
  {
    const DMDALocalInfo g = grid.owned();
    PetscScalar ***f = nullptr, ***l = nullptr;
    PetscScalar** a = nullptr;
    NS2D_CHECK(DMDAVecGetArrayDOF(grid.velocity_dm(), faces, &f));
    NS2D_CHECK(DMDAVecGetArrayDOF(grid.velocity_dm(), viscous_faces, &l));
    NS2D_CHECK(DMDAVecGetArray(grid.pressure_dm(), cells, &a));
    for (PetscInt j = g.ys; j < g.ys + g.ym; ++j)
      for (PetscInt i = g.xs; i < g.xs + g.xm; ++i) {
        a[j][i] = grid.dx(i) * grid.dy(j);
        f[j][i][0] = (grid.centre_x(i + 1) - grid.centre_x(i)) * grid.dy(j);
        f[j][i][1] = grid.dx(i) * (grid.centre_y(j + 1) - grid.centre_y(j));
        for (int c = 0; c < 2; ++c)
          l[j][i][c] = 0.25 * (grid.face_x(c, i + 1) - grid.face_x(c, i - 1)) *
                       (grid.face_y(c, j + 1) - grid.face_y(c, j - 1));
      }
    NS2D_CHECK(DMDAVecRestoreArray(grid.pressure_dm(), cells, &a));
    NS2D_CHECK(DMDAVecRestoreArrayDOF(grid.velocity_dm(), viscous_faces, &l));
    NS2D_CHECK(DMDAVecRestoreArrayDOF(grid.velocity_dm(), faces, &f));
  }
  OwnedVec inflow, walls;
  const OwnedMat G = create_gradient(grid), D = create_divergence(grid, inflow),
                 L = create_laplacian(grid, walls);
  NS2D_CHECK(MatDiagonalScale(G, faces, nullptr));
  NS2D_CHECK(MatDiagonalScale(D, cells, nullptr));
  OwnedMat GT;
  NS2D_CHECK(MatTranspose(G, MAT_INITIAL_MATRIX, GT.out()));
  NS2D_CHECK(MatAXPY(GT, 1, D, DIFFERENT_NONZERO_PATTERN));
  PetscReal norm = 0;
  NS2D_CHECK(MatNorm(GT, NORM_INFINITY, &norm));
  EXPECT_LE(norm, 1e-14);
  NS2D_CHECK(MatDiagonalScale(L, viscous_faces, nullptr));
  OwnedMat LT;
  NS2D_CHECK(MatTranspose(L, MAT_INITIAL_MATRIX, LT.out()));
  NS2D_CHECK(MatAXPY(LT, -1, L, DIFFERENT_NONZERO_PATTERN));
  NS2D_CHECK(MatNorm(LT, NORM_INFINITY, &norm));
  EXPECT_LE(norm, 1e-13);
}

// u = sin x cos y F, v = -cos x sin y F, F = exp(-2 nu t), solves the equations in [0, pi]^2 with
// free-slip walls (zero normal velocity, zero tangential stress), here on grids uniform over
// [pi/2 - 1/2, pi/2 + 1/2]^2 with h = 1/8, 1/16, 1/32 and the ratio 1.2, 1.2^(1/2), 1.2^(1/4).
TEST(Ns2dStretchedGrid, TaylorGreenInAFreeSlipBoxIsSecondOrder) {
  const double nu = 0.05, end = 1;
  const auto exact = [&](double t) {
    const double decay = std::exp(-2 * nu * t);
    return [=](int c, double x, double y) {
      return c == 0 ? decay * std::sin(x) * std::cos(y) : -decay * std::cos(x) * std::sin(y);
    };
  };
  std::vector<double> errors;
  for (int level : {0, 1, 2}) {
    GridSpec s;
    s.lx = s.ly = kPi;
    s.free_slip = true;
    const double h = 0.125 / (1 << level);
    s.stretch_x = s.stretch_y =
        Stretching{h, 0.5 * kPi - 0.5, 0.5 * kPi + 0.5, std::pow(1.2, 1.0 / (1 << level))};
    const StaggeredGrid grid(PETSC_COMM_WORLD, s);
    const int steps = 8 << level;
    const double dt = end / steps;
    FractionalStep solver(grid, nu, dt);
    NS2D_CHECK(VecCopy(velocity_vector(grid, exact(0)), solver.velocity()));
    const double pressure_decay = std::exp(4 * nu * 0.5 * dt);
    NS2D_CHECK(VecCopy(pressure_vector(grid,
                                       [&](double x, double y) {
                                         return 0.25 * pressure_decay * (std::cos(2 * x) + std::cos(2 * y));
                                       }),
                       solver.pressure()));
    for (int k = 0; k < steps; ++k) solver.step();
    errors.push_back(testing::rms_error(grid, solver.velocity(), exact(solver.time())));
    NS2D_CHECK(PetscPrintf(PETSC_COMM_WORLD, "stretched Taylor-Green: %d x %d cells, rms error %.3e\n",
                           grid.spec().nx, grid.spec().ny, errors.back()));
  }
  expect_order(errors, 1.8, "stretched Taylor-Green");
}

TEST(Ns2dStretchedGrid, OneAndTwoRanksAgreeInAFreeStream) {
  GridSpec s;
  s.x0 = -4;
  s.y0 = -4;
  s.lx = 12;
  s.ly = 8;
  s.free_stream = true;
  s.stretch_x = Stretching{0.125, -1.5, 2.5, 1.1};
  s.stretch_y = Stretching{0.125, -1.5, 1.5, 1.1};
  const StaggeredGrid split(PETSC_COMM_WORLD, s), whole(PETSC_COMM_SELF, s);
  const double dt = 0.4 * split.hx();
  FractionalStep a(split, 0.05, dt, ConvectionScheme::quick), b(whole, 0.05, dt, ConvectionScheme::quick);
  Markers markers;
  for (int k = 0; k < 25; ++k)
    markers.push_back({0.5 * std::cos(2 * kPi * k / 25), 0.1 + 0.5 * std::sin(2 * kPi * k / 25)});
  for (FractionalStep* solver : {&a, &b}) {
    solver->set_immersed_boundary(markers, kPi / 25);
    NS2D_CHECK(KSPSetTolerances(solver->poisson_solver(), 1e-12, 1e-50, PETSC_DEFAULT, PETSC_DEFAULT));
  }
  OwnedVec divergence;
  NS2D_CHECK(DMCreateGlobalVector(split.pressure_dm(), divergence.out()));
  for (int k = 0; k < 10; ++k) {
    a.step();
    b.step();
  }
  a.divergence(a.velocity(), divergence);
  PetscReal largest = 0;
  NS2D_CHECK(VecNorm(divergence, NORM_INFINITY, &largest));
  const double difference = testing::max_difference(split, a.velocity(), whole, b.velocity(), true);
  NS2D_CHECK(PetscPrintf(PETSC_COMM_WORLD,
                         "stretched free stream (%d x %d), 1 vs 2 ranks after 10 steps: %.1e, |div u| %.1e\n",
                         split.spec().nx, split.spec().ny, difference, largest));
  EXPECT_LE(difference, 1e-10);
  EXPECT_LE(largest, 1e-9);
}

TEST(Ns2dStretchedGrid, RefusesMarkersOutsideTheBoxAndBadStretchings) {
  const StaggeredGrid grid(PETSC_COMM_WORLD, stretched_cavity(0));
  try {
    create_interpolation(grid, {{0.5, 0.5}, {0.6, 0.5}});
    FAIL() << "a marker 0.4 cells from the box's edge";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "ns2d interpolation: a marker at (0.6, 0.5) is not two cells inside the uniform box "
                 "[0.375, 0.625] x [0.375, 0.625]");
  }
  GridSpec periodic = stretched_cavity(0);
  periodic.periodic_y = true;
  EXPECT_THROW(
      {
        try {
          StaggeredGrid g(PETSC_COMM_WORLD, periodic);
        } catch (const std::invalid_argument& e) {
          EXPECT_STREQ(e.what(), "ns2d grid: the stretching in y needs a non-periodic direction");
          throw;
        }
      },
      std::invalid_argument);
  GridSpec ragged = stretched_cavity(0);
  ragged.stretch_x.box_hi = 0.63;
  EXPECT_THROW(
      {
        try {
          StaggeredGrid g(PETSC_COMM_WORLD, ragged);
        } catch (const std::invalid_argument& e) {
          EXPECT_STREQ(
              e.what(),
              "ns2d grid: the stretching in x: the box must lie in the domain and hold a whole number "
              "of cells");
          throw;
        }
      },
      std::invalid_argument);
}

}  // namespace
}  // namespace fsidoe::ns2d
