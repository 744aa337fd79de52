// Lid-driven cavity at Re = 100 to steady state against Ghia, Ghia & Shin (1982, J. Comput. Phys. 48,
// 387-411): u on the vertical centreline (their Table I) and v on the horizontal one (Table II) within
// 2 % of the lid velocity, on 32 x 32 cells (64 x 64 in the long test, -DFSIDOE_LONG_TESTS=ON). The 30
// tabulated values below agree digit for digit with independent public transcriptions of both tables.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "solver/fluid/ns2d/fractional_step.hpp"
#include "tests/unit/ns2d/fields.hpp"

#ifndef NS2D_CAVITY_CELLS
#define NS2D_CAVITY_CELLS 32
#endif

namespace fsidoe::ns2d {
namespace {

struct Sample {
  double position, velocity;
};

// Ghia et al. Table I, Re = 100: u(x = 0.5, y), the walls left out.
const std::vector<Sample> kGhiaU = {
    {0.9766, 0.84123},  {0.9688, 0.78871},  {0.9609, 0.73722},  {0.9531, 0.68717},  {0.8516, 0.23151},
    {0.7344, 0.00332},  {0.6172, -0.13641}, {0.5000, -0.20581}, {0.4531, -0.21090}, {0.2813, -0.15662},
    {0.1719, -0.10150}, {0.1016, -0.06434}, {0.0703, -0.04775}, {0.0625, -0.04192}, {0.0547, -0.03717}};

// Ghia et al. Table II, Re = 100: v(x, y = 0.5), the walls left out.
const std::vector<Sample> kGhiaV = {
    {0.9688, -0.05906}, {0.9609, -0.07391}, {0.9531, -0.08864}, {0.9453, -0.10313}, {0.9063, -0.16914},
    {0.8594, -0.22445}, {0.8047, -0.24533}, {0.5000, 0.05454},  {0.2344, 0.17527},  {0.2266, 0.17507},
    {0.1563, 0.16077},  {0.0938, 0.12317},  {0.0781, 0.10890},  {0.0703, 0.10091},  {0.0625, 0.09233}};

// Component c along the centreline through the faces at index `line` (u: i = line, v: j = line), every
// rank's share summed into one profile, with the wall values at both ends.
std::vector<Sample> centreline(const StaggeredGrid& grid, Vec velocity, int c, int line, double low_wall,
                               double high_wall) {
  const int n = c == 0 ? grid.spec().ny : grid.spec().nx;
  std::vector<double> mine(n, 0.0), all(n, 0.0);
  const DMDALocalInfo g = grid.owned();
  const PetscScalar*** w = nullptr;
  NS2D_CHECK(DMDAVecGetArrayDOFRead(grid.velocity_dm(), velocity, &w));
  for (PetscInt j = g.ys; j < g.ys + g.ym; ++j)
    for (PetscInt i = g.xs; i < g.xs + g.xm; ++i)
      if ((c == 0 ? i : j) == line) mine[c == 0 ? j : i] = w[j][i][c];
  NS2D_CHECK(DMDAVecRestoreArrayDOFRead(grid.velocity_dm(), velocity, &w));
  MPI_Allreduce(mine.data(), all.data(), n, MPI_DOUBLE, MPI_SUM, grid.comm());
  std::vector<Sample> profile = {{0.0, low_wall}};
  for (int k = 0; k < n; ++k) profile.push_back({(k + 0.5) / n, all[k]});
  profile.push_back({1.0, high_wall});
  return profile;
}

// Largest |profile - reference| (as `velocity`) and where (as `position`), the profile interpolated
// linearly to the reference positions.
Sample largest_deviation(const std::vector<Sample>& profile, const std::vector<Sample>& reference) {
  Sample worst = {0, 0};
  for (const Sample& r : reference) {
    const auto above = std::find_if(profile.begin(), profile.end(),
                                    [&](const Sample& s) { return s.position >= r.position; });
    const Sample &b = *above, &a = *(above - 1);
    const double value =
        a.velocity + (b.velocity - a.velocity) * (r.position - a.position) / (b.position - a.position);
    if (std::abs(value - r.velocity) > worst.velocity) worst = {r.position, std::abs(value - r.velocity)};
  }
  return worst;
}

class Ns2dCavity : public ::testing::TestWithParam<ConvectionScheme> {};

TEST_P(Ns2dCavity, Re100CentrelinesMatchGhiaWithinTwoPercent) {
  const int n = NS2D_CAVITY_CELLS;
  GridSpec s;
  s.nx = s.ny = n;
  s.walls.north_u = 1;
  const StaggeredGrid grid(PETSC_COMM_WORLD, s);
  const double dt = 0.64 / n;  // CFL 0.64 under the lid
  FractionalStep solver(grid, 1.0 / 100, dt, GetParam());
  OwnedVec before;
  NS2D_CHECK(VecDuplicate(solver.velocity(), before.out()));
  // Steady when the velocity changes by less than 1e-4 of the lid velocity per unit time: the centrelines
  // then move by less than 1e-4 from one such state to a ten times stricter one.
  double rate = 1;
  while (rate > 1e-4 && solver.time() < 60) {
    NS2D_CHECK(VecCopy(solver.velocity(), before));
    solver.step();
    NS2D_CHECK(VecAXPY(before, -1, solver.velocity()));
    PetscReal change = 0;
    NS2D_CHECK(VecNorm(before, NORM_INFINITY, &change));
    rate = change / dt;
  }
  const std::vector<Sample> u = centreline(grid, solver.velocity(), 0, n / 2 - 1, 0, 1);
  const std::vector<Sample> v = centreline(grid, solver.velocity(), 1, n / 2 - 1, 0, 0);
  const Sample du = largest_deviation(u, kGhiaU), dv = largest_deviation(v, kGhiaV);
  const auto by_velocity = [](const Sample& a, const Sample& b) { return a.velocity < b.velocity; };
  const Sample u_min = *std::min_element(u.begin(), u.end(), by_velocity);
  const Sample v_min = *std::min_element(v.begin(), v.end(), by_velocity);
  const Sample v_max = *std::max_element(v.begin(), v.end(), by_velocity);
  NS2D_CHECK(PetscPrintf(
      PETSC_COMM_WORLD,
      "cavity Re 100, %d^2: steady at t = %.1f (%d steps, rate %.1e); largest deviation from "
      "Ghia: u %.4f at y = %.4f, v %.4f at x = %.4f; extremes on the faces: u min %.4f at "
      "y = %.3f, v min %.4f at x = %.3f, v max %.4f at x = %.3f\n",
      n, solver.time(), solver.steps(), rate, du.velocity, du.position, dv.velocity, dv.position,
      u_min.velocity, u_min.position, v_min.velocity, v_min.position, v_max.velocity, v_max.position));
  EXPECT_LE(rate, 1e-4);
  EXPECT_LE(du.velocity, 0.02);
  EXPECT_LE(dv.velocity, 0.02);
}

INSTANTIATE_TEST_SUITE_P(Schemes, Ns2dCavity,
                         ::testing::Values(ConvectionScheme::central, ConvectionScheme::quick));

}  // namespace
}  // namespace fsidoe::ns2d
