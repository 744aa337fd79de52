// The fractional-step solver on the decaying Taylor-Green vortex in a periodic box: second-order
// convergence of the velocity with the grid (dt in proportion to h), a divergence-free velocity to the
// pressure solve's tolerance, and the same flow on one rank and on two.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "solver/fluid/ns2d/fractional_step.hpp"
#include "solver/fluid/ns2d/operators/operators.hpp"
#include "tests/unit/ns2d/fields.hpp"

namespace fsidoe::ns2d {
namespace {

using testing::kPi;
using testing::max_error;
using testing::periodic_box;

constexpr double kViscosity = 0.05;

// u = U + sin x' cos y F, v = -cos x' sin y F, p = (cos 2x' + cos 2y) F^2 / 4, with x' = x - U t and
// F = exp(-2 nu t): the vortex carried at U along x (Galilean invariance), at rest for U = 0.
testing::VelocityField velocity_at(double t, double carried = 0) {
  const double decay = std::exp(-2 * kViscosity * t);
  return [=](int c, double x, double y) {
    const double xs = x - carried * t;
    return c == 0 ? carried + decay * std::sin(xs) * std::cos(y) : -decay * std::cos(xs) * std::sin(y);
  };
}

testing::ScalarField pressure_at(double t, double carried = 0) {
  const double decay = std::exp(-4 * kViscosity * t);
  return
      [=](double x, double y) { return 0.25 * decay * (std::cos(2 * (x - carried * t)) + std::cos(2 * y)); };
}

// Taylor-Green plus a bump of u that is not divergence-free and no single Fourier mode, so that the
// first projections have work to do (from a zero pressure).
void start_perturbed(const StaggeredGrid& grid, FractionalStep& solver) {
  const auto exact = velocity_at(0);
  const auto perturbed = [&](int c, double x, double y) {
    return exact(c, x, y) + (c == 0 ? 0.3 * std::exp(-(x - kPi) * (x - kPi) - (y - 2) * (y - 2)) : 0.0);
  };
  NS2D_CHECK(VecCopy(testing::velocity_vector(grid, perturbed), solver.velocity()));
}

// The solver with the exact state at t = 0 (velocity) and t = -dt/2 (pressure).
void start_taylor_green(const StaggeredGrid& grid, FractionalStep& solver, double dt, double carried = 0) {
  NS2D_CHECK(VecCopy(testing::velocity_vector(grid, velocity_at(0, carried)), solver.velocity()));
  NS2D_CHECK(VecCopy(testing::pressure_vector(grid, pressure_at(-0.5 * dt, carried)), solver.pressure()));
}

struct Convergence {
  ConvectionScheme scheme;
  double carried;  // U
  double order_at_least;
};

// The rms velocity error at t = 1 on 16^2, 32^2, 64^2 (dt = 2/n, about h/3, so that the time error
// shrinks with the space error) and its order. Measured: central 2.00, 2.00 at rest and 2.21, 2.10
// carried at U = 2; QUICK 1.93, 1.96 carried, but 3.60, 1.48 at rest (1.48, 1.50 on 32^2-128^2), where
// the upwind direction flips inside the vortex: the flip costs order, not accuracy (QUICK's error at
// rest is below central's from 32^2 on). The pressure (max norm, up to a constant): 1.91-2.17 in all four.
class Ns2dTaylorGreenConvergence : public ::testing::TestWithParam<Convergence> {};

TEST_P(Ns2dTaylorGreenConvergence, VelocityIsSecondOrderInSpaceAndTime) {
  const Convergence& c = GetParam();
  const double end = 1.0;
  std::vector<double> errors, pressure_errors;
  for (int n : {16, 32, 64}) {
    const StaggeredGrid grid(PETSC_COMM_WORLD, periodic_box(n));
    const int steps = n / 2;
    const double dt = end / steps;
    FractionalStep solver(grid, kViscosity, dt, c.scheme);
    start_taylor_green(grid, solver, dt, c.carried);
    for (int k = 0; k < steps; ++k) solver.step();
    const auto exact = velocity_at(solver.time(), c.carried);
    errors.push_back(testing::rms_error(grid, solver.velocity(), exact));
    // The pressure lives at t - dt/2.
    pressure_errors.push_back(testing::max_error_up_to_constant(
        grid, solver.pressure(), pressure_at(solver.time() - 0.5 * dt, c.carried)));
    NS2D_CHECK(PetscPrintf(PETSC_COMM_WORLD,
                           "Taylor-Green %d^2, %s, U = %g: velocity error rms %.3e, max %.3e\n", n,
                           c.scheme == ConvectionScheme::central ? "central" : "QUICK", c.carried,
                           errors.back(), max_error(grid, solver.velocity(), exact)));
  }
  for (size_t k = 1; k < errors.size(); ++k) {
    const double order = std::log2(errors[k - 1] / errors[k]);
    const double pressure_order = std::log2(pressure_errors[k - 1] / pressure_errors[k]);
    NS2D_CHECK(PetscPrintf(PETSC_COMM_WORLD, "order %.2f (pressure, max norm: %.3e -> %.3e, order %.2f)\n",
                           order, pressure_errors[k - 1], pressure_errors[k], pressure_order));
    EXPECT_GE(order, c.order_at_least);
    EXPECT_GE(pressure_order, c.order_at_least);
  }
  EXPECT_LE(errors.back(), c.carried == 0 ? 5e-5 : 2e-3);
}

INSTANTIATE_TEST_SUITE_P(SchemesAndCarriers, Ns2dTaylorGreenConvergence,
                         ::testing::Values(Convergence{ConvectionScheme::central, 0, 1.9},
                                           Convergence{ConvectionScheme::central, 2, 1.9},
                                           Convergence{ConvectionScheme::quick, 2, 1.9},
                                           Convergence{ConvectionScheme::quick, 0, 1.4}));

// u^(n+1) = u* - dt G phi, so D u^(n+1) = -dt (D G phi - D u*/dt): the Poisson residual times dt.
TEST(Ns2dTaylorGreen, VelocityIsDivergenceFreeToTheSolverTolerance) {
  const StaggeredGrid grid(PETSC_COMM_WORLD, periodic_box(32));
  const double dt = 0.1;
  FractionalStep solver(grid, kViscosity, dt);
  NS2D_CHECK(KSPSetTolerances(solver.poisson_solver(), 1e-12, 1e-50, PETSC_DEFAULT, PETSC_DEFAULT));
  start_perturbed(grid, solver);
  OwnedVec divergence;
  NS2D_CHECK(DMCreateGlobalVector(grid.pressure_dm(), divergence.out()));
  for (int k = 0; k < 5; ++k) {
    solver.step();
    solver.divergence(solver.velocity(), divergence);
    PetscReal largest = 0;
    NS2D_CHECK(VecNorm(divergence, NORM_INFINITY, &largest));
    // |D u| ~ 0.3 / h ~ 2 before the first projection; the solve takes that down by its relative tolerance.
    EXPECT_LE(largest, 1e-10) << "step " << k + 1 << ", " << solver.poisson_iterations() << " iterations";
    if (k == 0)
      NS2D_CHECK(PetscPrintf(PETSC_COMM_WORLD,
                             "first projection: max |D u| %.2e after %d GMRES+BoomerAMG iterations\n",
                             largest, static_cast<int>(solver.poisson_iterations())));
  }
}

TEST(Ns2dTaylorGreen, OneAndTwoRanksGiveTheSameFlow) {
  const GridSpec s = periodic_box(24);
  const StaggeredGrid split(PETSC_COMM_WORLD, s), whole(PETSC_COMM_SELF, s);
  const double dt = 0.1;
  FractionalStep a(split, kViscosity, dt), b(whole, kViscosity, dt);
  for (FractionalStep* solver : {&a, &b})
    NS2D_CHECK(KSPSetTolerances(solver->poisson_solver(), 1e-12, 1e-50, PETSC_DEFAULT, PETSC_DEFAULT));
  start_perturbed(split, a);
  start_perturbed(whole, b);
  for (int k = 0; k < 10; ++k) {
    a.step();
    b.step();
  }
  const double du = testing::max_difference(split, a.velocity(), whole, b.velocity(), true);
  NS2D_CHECK(PetscPrintf(PETSC_COMM_WORLD, "1 vs 2 ranks after 10 steps: velocity differs by %.2e\n", du));
  EXPECT_LE(du, 1e-10);
}

// BoomerAMG is the pressure solve's default; the options database under the prefix ns2d_ chooses
// another: BoomerAMG and GAMG give the GMRES + Jacobi flow to the solve's tolerance, in far fewer
// iterations.
TEST(Ns2dTaylorGreen, PressurePreconditionerFromTheOptionsDatabase) {
  {
    const StaggeredGrid grid(PETSC_COMM_WORLD, periodic_box(8));
    const FractionalStep solver(grid, kViscosity, 0.1);
    PC pc = nullptr;
    NS2D_CHECK(KSPGetPC(solver.poisson_solver(), &pc));
    PCType type = nullptr;
    NS2D_CHECK(PCGetType(pc, &type));
    EXPECT_STREQ(type, PCHYPRE);
  }
  const StaggeredGrid grid(PETSC_COMM_WORLD, periodic_box(32));
  const double dt = 0.1;
  const auto run = [&](const char* pc, OwnedVec& velocity) {
    NS2D_CHECK(PetscOptionsSetValue(nullptr, "-ns2d_pc_type", pc));
    NS2D_CHECK(PetscOptionsSetValue(nullptr, "-ns2d_ksp_rtol", "1e-12"));
    FractionalStep solver(grid, kViscosity, dt);
    NS2D_CHECK(PetscOptionsClearValue(nullptr, "-ns2d_pc_type"));
    NS2D_CHECK(PetscOptionsClearValue(nullptr, "-ns2d_ksp_rtol"));
    PC chosen = nullptr;
    NS2D_CHECK(KSPGetPC(solver.poisson_solver(), &chosen));
    PetscBool matches = PETSC_FALSE;
    NS2D_CHECK(PetscObjectTypeCompare(reinterpret_cast<PetscObject>(chosen), pc, &matches));
    EXPECT_TRUE(matches) << pc;
    start_perturbed(grid, solver);
    solver.step();
    NS2D_CHECK(PetscPrintf(PETSC_COMM_WORLD, "first projection with -ns2d_pc_type %s: %d iterations\n", pc,
                           static_cast<int>(solver.poisson_iterations())));
    NS2D_CHECK(VecDuplicate(solver.velocity(), velocity.out()));
    NS2D_CHECK(VecCopy(solver.velocity(), velocity));
    return solver.poisson_iterations();
  };
  OwnedVec jacobi, hypre, gamg;
  const PetscInt jacobi_iterations = run(PCJACOBI, jacobi);
  for (auto* multigrid : {&hypre, &gamg}) {
    const PetscInt iterations = run(multigrid == &hypre ? PCHYPRE : PCGAMG, *multigrid);
    EXPECT_LT(iterations, jacobi_iterations / 4);
    NS2D_CHECK(VecAXPY(*multigrid, -1, jacobi));
    PetscReal difference = 0;
    NS2D_CHECK(VecNorm(*multigrid, NORM_INFINITY, &difference));
    EXPECT_LE(difference, 1e-9);
  }
}

}  // namespace
}  // namespace fsidoe::ns2d
