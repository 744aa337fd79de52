// Analytic fields sampled on the staggered grid, and their distance to grid vectors, for the ns2d tests.
#pragma once

#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <functional>

#include "solver/fluid/ns2d/grid.hpp"

namespace fsidoe::ns2d::testing {

constexpr double kPi = 3.14159265358979323846;

// The doubly periodic box [0, side]² of n × n cells (2π by default: the Taylor–Green period).
inline GridSpec periodic_box(int n, double side = 2 * kPi) {
  GridSpec s;
  s.nx = s.ny = n;
  s.lx = s.ly = side;
  s.periodic_x = s.periodic_y = true;
  return s;
}

// f(component, x, y) on the unknown faces and a free stream's outlet, zero on the other pinned ones.
using VelocityField = std::function<double(int, double, double)>;
using ScalarField = std::function<double(double, double)>;

inline OwnedVec velocity_vector(const StaggeredGrid& grid, const VelocityField& f) {
  OwnedVec v;
  NS2D_CHECK(DMCreateGlobalVector(grid.velocity_dm(), v.out()));
  const DMDALocalInfo g = grid.owned();
  PetscScalar*** a = nullptr;
  NS2D_CHECK(DMDAVecGetArrayDOF(grid.velocity_dm(), v, &a));
  for (PetscInt j = g.ys; j < g.ys + g.ym; ++j)
    for (PetscInt i = g.xs; i < g.xs + g.xm; ++i)
      for (int c = 0; c < 2; ++c)
        a[j][i][c] = grid.is_pinned(c, i, j) && !grid.is_outflow(c, i)
                         ? 0.0
                         : f(c, grid.face_x(c, i), grid.face_y(c, j));
  NS2D_CHECK(DMDAVecRestoreArrayDOF(grid.velocity_dm(), v, &a));
  return v;
}

inline OwnedVec pressure_vector(const StaggeredGrid& grid, const ScalarField& f) {
  OwnedVec p;
  NS2D_CHECK(DMCreateGlobalVector(grid.pressure_dm(), p.out()));
  const DMDALocalInfo g = grid.owned();
  PetscScalar** a = nullptr;
  NS2D_CHECK(DMDAVecGetArray(grid.pressure_dm(), p, &a));
  for (PetscInt j = g.ys; j < g.ys + g.ym; ++j)
    for (PetscInt i = g.xs; i < g.xs + g.xm; ++i) a[j][i] = f(grid.centre_x(i), grid.centre_y(j));
  NS2D_CHECK(DMDAVecRestoreArray(grid.pressure_dm(), p, &a));
  return p;
}

inline double global_max(const StaggeredGrid& grid, double local) {
  double global = 0;
  MPI_Allreduce(&local, &global, 1, MPI_DOUBLE, MPI_MAX, grid.comm());
  return global;
}

// Calls visit(v - f) for every velocity face this rank owns (f taken as zero on the pinned ones but
// a free stream's outlet).
template <class Visit>
void for_each_face_error(const StaggeredGrid& grid, Vec v, const VelocityField& f, Visit visit) {
  const DMDALocalInfo g = grid.owned();
  const PetscScalar*** a = nullptr;
  NS2D_CHECK(DMDAVecGetArrayDOFRead(grid.velocity_dm(), v, &a));
  for (PetscInt j = g.ys; j < g.ys + g.ym; ++j)
    for (PetscInt i = g.xs; i < g.xs + g.xm; ++i)
      for (int c = 0; c < 2; ++c) {
        const double exact = grid.is_pinned(c, i, j) && !grid.is_outflow(c, i)
                                 ? 0.0
                                 : f(c, grid.face_x(c, i), grid.face_y(c, j));
        visit(a[j][i][c] - exact);
      }
  NS2D_CHECK(DMDAVecRestoreArrayDOFRead(grid.velocity_dm(), v, &a));
}

// Largest |v - f| over all faces (f taken as zero on the pinned ones), over all ranks.
inline double max_error(const StaggeredGrid& grid, Vec v, const VelocityField& f) {
  double worst = 0;
  for_each_face_error(grid, v, f, [&](double e) { worst = std::max(worst, std::abs(e)); });
  return global_max(grid, worst);
}

// Root mean square of v - f over all faces of all ranks (f taken as zero on the pinned ones).
inline double rms_error(const StaggeredGrid& grid, Vec v, const VelocityField& f) {
  double sum = 0;
  for_each_face_error(grid, v, f, [&](double e) { sum += e * e; });
  double total = 0;
  MPI_Allreduce(&sum, &total, 1, MPI_DOUBLE, MPI_SUM, grid.comm());
  return std::sqrt(total / (2.0 * grid.spec().nx * grid.spec().ny));
}

inline double max_error(const StaggeredGrid& grid, Vec p, const ScalarField& f) {
  const DMDALocalInfo g = grid.owned();
  const PetscScalar** a = nullptr;
  NS2D_CHECK(DMDAVecGetArrayRead(grid.pressure_dm(), p, &a));
  double worst = 0;
  for (PetscInt j = g.ys; j < g.ys + g.ym; ++j)
    for (PetscInt i = g.xs; i < g.xs + g.xm; ++i)
      worst = std::max(worst, std::abs(a[j][i] - f(grid.centre_x(i), grid.centre_y(j))));
  NS2D_CHECK(DMDAVecRestoreArrayRead(grid.pressure_dm(), p, &a));
  return global_max(grid, worst);
}

// Largest |p - f - c| with c the mean of p - f: pressures are defined up to a constant.
inline double max_error_up_to_constant(const StaggeredGrid& grid, Vec p, const ScalarField& f) {
  OwnedVec difference = pressure_vector(grid, f);
  NS2D_CHECK(VecAYPX(difference, -1, p));
  PetscScalar sum = 0;
  PetscInt size = 0;
  NS2D_CHECK(VecSum(difference, &sum));
  NS2D_CHECK(VecGetSize(difference, &size));
  NS2D_CHECK(VecShift(difference, -sum / size));
  PetscReal largest = 0;
  NS2D_CHECK(VecNorm(difference, NORM_INFINITY, &largest));
  return largest;
}

// Largest difference between a vector on `split` (PETSC_COMM_WORLD) and one on `whole` (a one-rank copy
// of the same grid on PETSC_COMM_SELF), point by point, over all ranks.
inline double max_difference(const StaggeredGrid& split, Vec a, const StaggeredGrid& whole, Vec b,
                             bool velocity) {
  DM da = velocity ? split.velocity_dm() : split.pressure_dm();
  DM db = velocity ? whole.velocity_dm() : whole.pressure_dm();
  const DMDALocalInfo g = split.owned();
  const PetscInt dof = velocity ? 2 : 1;
  const PetscScalar ***x = nullptr, ***y = nullptr;
  NS2D_CHECK(DMDAVecGetArrayDOFRead(da, a, &x));
  NS2D_CHECK(DMDAVecGetArrayDOFRead(db, b, &y));
  double worst = 0;
  for (PetscInt j = g.ys; j < g.ys + g.ym; ++j)
    for (PetscInt i = g.xs; i < g.xs + g.xm; ++i)
      for (PetscInt c = 0; c < dof; ++c) worst = std::max(worst, std::abs(x[j][i][c] - y[j][i][c]));
  NS2D_CHECK(DMDAVecRestoreArrayDOFRead(db, b, &y));
  NS2D_CHECK(DMDAVecRestoreArrayDOFRead(da, a, &x));
  return global_max(split, worst);
}

}  // namespace fsidoe::ns2d::testing
