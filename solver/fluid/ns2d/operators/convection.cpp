// Convection div(u u) on the staggered grid in conservative form, with central interpolation of the
// transported velocity to the faces of each momentum cell (Harlow & Welch 1965; the second-order,
// energy-conserving choice of Morinishi, Lund, Vasilyev & Moin 1998 on a uniform grid). Nonlinear, so a
// shell matrix: MatMult(N, u, y) gives y = N(u). Wall ghosts come from StaggeredGrid::velocity_to_local.
#include "fluid/ns2d/operators/operators.hpp"

namespace fsidoe::ns2d {
namespace {

struct Convection {
  const StaggeredGrid* grid = nullptr;
  OwnedVec local;  // ghosted copy of the velocity being convected
};

PetscErrorCode destroy_convection(void* context) {
  delete static_cast<Convection*>(context);
  return 0;
}

void apply(const Convection& n, Vec velocity, Vec result) {
  const StaggeredGrid& grid = *n.grid;
  DM dm = grid.velocity_dm();
  grid.velocity_to_local(velocity, n.local);
  DMDALocalInfo g;
  NS2D_CHECK(DMDAGetLocalInfo(dm, &g));
  const PetscScalar*** w = nullptr;
  PetscScalar*** y = nullptr;
  NS2D_CHECK(DMDAVecGetArrayDOFRead(dm, n.local, &w));
  NS2D_CHECK(DMDAVecGetArrayDOF(dm, result, &y));
  const double hx = grid.hx(), hy = grid.hy();
  for (PetscInt j = g.ys; j < g.ys + g.ym; ++j) {
    for (PetscInt i = g.xs; i < g.xs + g.xm; ++i) {
      // x momentum on u(i, j): u u through the cell centres east and west, u v through the corners
      // north and south.
      if (grid.is_pinned(0, i, j)) {
        y[j][i][0] = 0;
      } else {
        const double ue = 0.5 * (w[j][i][0] + w[j][i + 1][0]), uw = 0.5 * (w[j][i - 1][0] + w[j][i][0]);
        const double un = 0.5 * (w[j][i][0] + w[j + 1][i][0]), vn = 0.5 * (w[j][i][1] + w[j][i + 1][1]);
        const double us = 0.5 * (w[j - 1][i][0] + w[j][i][0]),
                     vs = 0.5 * (w[j - 1][i][1] + w[j - 1][i + 1][1]);
        y[j][i][0] = (ue * ue - uw * uw) / hx + (un * vn - us * vs) / hy;
      }
      // y momentum on v(i, j): u v through the corners east and west, v v through the cell centres
      // north and south.
      if (grid.is_pinned(1, i, j)) {
        y[j][i][1] = 0;
      } else {
        const double ue = 0.5 * (w[j][i][0] + w[j + 1][i][0]), ve = 0.5 * (w[j][i][1] + w[j][i + 1][1]);
        const double uw = 0.5 * (w[j][i - 1][0] + w[j + 1][i - 1][0]),
                     vw = 0.5 * (w[j][i - 1][1] + w[j][i][1]);
        const double vn = 0.5 * (w[j][i][1] + w[j + 1][i][1]), vs = 0.5 * (w[j - 1][i][1] + w[j][i][1]);
        y[j][i][1] = (ue * ve - uw * vw) / hx + (vn * vn - vs * vs) / hy;
      }
    }
  }
  NS2D_CHECK(DMDAVecRestoreArrayDOF(dm, result, &y));
  NS2D_CHECK(DMDAVecRestoreArrayDOFRead(dm, n.local, &w));
}

// PETSc calls this through the shell; an exception must not cross PETSc's C frames.
PetscErrorCode mult_convection(Mat N, Vec velocity, Vec result) {
  void* context = nullptr;
  PetscCall(MatShellGetContext(N, &context));
  try {
    apply(*static_cast<const Convection*>(context), velocity, result);
  } catch (const std::exception& e) {
    SETERRQ(PetscObjectComm(reinterpret_cast<PetscObject>(N)), PETSC_ERR_LIB, "%s", e.what());
  }
  return 0;
}

}  // namespace

OwnedMat create_convection(const StaggeredGrid& grid) {
  auto* context = new Convection{&grid, {}};
  OwnedMat N;
  PetscInt local_size = 0, size = 0;
  {
    OwnedVec v;
    NS2D_CHECK(DMCreateGlobalVector(grid.velocity_dm(), v.out()));
    NS2D_CHECK(VecGetLocalSize(v, &local_size));
    NS2D_CHECK(VecGetSize(v, &size));
  }
  try {
    NS2D_CHECK(DMCreateLocalVector(grid.velocity_dm(), context->local.out()));
    NS2D_CHECK(MatCreateShell(grid.comm(), local_size, local_size, size, size, context, N.out()));
  } catch (...) {
    delete context;
    throw;
  }
  // From here the matrix owns the context.
  NS2D_CHECK(MatShellSetContextDestroy(N, destroy_convection));
  NS2D_CHECK(MatShellSetOperation(N, MATOP_MULT, reinterpret_cast<void (*)(void)>(mult_convection)));
  NS2D_CHECK(MatSetOptionsPrefix(N, "ns2d_N_"));
  NS2D_CHECK(MatViewFromOptions(N, nullptr, "-mat_view"));
  return N;
}

}  // namespace fsidoe::ns2d
