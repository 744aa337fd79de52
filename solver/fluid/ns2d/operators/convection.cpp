// Convection div(u u) on the staggered grid in conservative form (Harlow & Welch 1965). Through each face
// of a momentum cell the advecting velocity is the average of the two nearest faces of its own
// component; the transported velocity is either that average too (the second-order, energy-conserving
// central scheme of Morinishi, Lund, Vasilyev & Moin 1998) or Leonard's (1979) upwind-biased QUICK.
// Nonlinear, so a shell matrix: MatMult(N, u, y) gives y = N(u). Wall ghosts, two layers, come from
// StaggeredGrid::velocity_to_local.
#include <exception>
#include <memory>

#include "fluid/ns2d/operators/operators.hpp"

namespace fsidoe::ns2d {
namespace {

struct Convection {
  const StaggeredGrid* grid = nullptr;
  ConvectionScheme scheme = ConvectionScheme::central;
  OwnedVec local;  // ghosted copy of the velocity being convected
};

// The transported value on the face between q_l and q_r (q_ll, q_rr one further out), advected at a.
double transported(ConvectionScheme scheme, double a, double q_ll, double q_l, double q_r, double q_rr) {
  if (scheme == ConvectionScheme::central) return 0.5 * (q_l + q_r);
  return a > 0 ? 0.75 * q_l + 0.375 * q_r - 0.125 * q_ll : 0.75 * q_r + 0.375 * q_l - 0.125 * q_rr;
}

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
  const ConvectionScheme s = n.scheme;
  for (PetscInt j = g.ys; j < g.ys + g.ym; ++j) {
    for (PetscInt i = g.xs; i < g.xs + g.xm; ++i) {
      // x momentum on u(i, j): fluxes through the cell centres east and west (advected by u), the cell
      // corners north and south (advected by v).
      if (grid.is_pinned(0, i, j)) {
        y[j][i][0] = 0;
      } else {
        const double ue = 0.5 * (w[j][i][0] + w[j][i + 1][0]), uw = 0.5 * (w[j][i - 1][0] + w[j][i][0]);
        const double vn = 0.5 * (w[j][i][1] + w[j][i + 1][1]),
                     vs = 0.5 * (w[j - 1][i][1] + w[j - 1][i + 1][1]);
        const double east =
            ue * transported(s, ue, w[j][i - 1][0], w[j][i][0], w[j][i + 1][0], w[j][i + 2][0]);
        const double west =
            uw * transported(s, uw, w[j][i - 2][0], w[j][i - 1][0], w[j][i][0], w[j][i + 1][0]);
        const double north =
            vn * transported(s, vn, w[j - 1][i][0], w[j][i][0], w[j + 1][i][0], w[j + 2][i][0]);
        const double south =
            vs * transported(s, vs, w[j - 2][i][0], w[j - 1][i][0], w[j][i][0], w[j + 1][i][0]);
        y[j][i][0] = (east - west) / hx + (north - south) / hy;
      }
      // y momentum on v(i, j): fluxes through the cell corners east and west (advected by u), the cell
      // centres north and south (advected by v).
      if (grid.is_pinned(1, i, j)) {
        y[j][i][1] = 0;
      } else {
        const double ue = 0.5 * (w[j][i][0] + w[j + 1][i][0]),
                     uw = 0.5 * (w[j][i - 1][0] + w[j + 1][i - 1][0]);
        const double vn = 0.5 * (w[j][i][1] + w[j + 1][i][1]), vs = 0.5 * (w[j - 1][i][1] + w[j][i][1]);
        const double east =
            ue * transported(s, ue, w[j][i - 1][1], w[j][i][1], w[j][i + 1][1], w[j][i + 2][1]);
        const double west =
            uw * transported(s, uw, w[j][i - 2][1], w[j][i - 1][1], w[j][i][1], w[j][i + 1][1]);
        const double north =
            vn * transported(s, vn, w[j - 1][i][1], w[j][i][1], w[j + 1][i][1], w[j + 2][i][1]);
        const double south =
            vs * transported(s, vs, w[j - 2][i][1], w[j - 1][i][1], w[j][i][1], w[j + 1][i][1]);
        y[j][i][1] = (east - west) / hx + (north - south) / hy;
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

OwnedMat create_convection(const StaggeredGrid& grid, ConvectionScheme scheme) {
  auto context = std::make_unique<Convection>();
  context->grid = &grid;
  context->scheme = scheme;
  NS2D_CHECK(DMCreateLocalVector(grid.velocity_dm(), context->local.out()));
  PetscInt local_size = 0, size = 0;
  {
    OwnedVec v;
    NS2D_CHECK(DMCreateGlobalVector(grid.velocity_dm(), v.out()));
    NS2D_CHECK(VecGetLocalSize(v, &local_size));
    NS2D_CHECK(VecGetSize(v, &size));
  }
  OwnedMat N;
  NS2D_CHECK(MatCreateShell(grid.comm(), local_size, local_size, size, size, context.get(), N.out()));
  NS2D_CHECK(MatShellSetContextDestroy(N, destroy_convection));
  context.release();  // the matrix owns it from here
  NS2D_CHECK(MatShellSetOperation(N, MATOP_MULT, reinterpret_cast<void (*)(void)>(mult_convection)));
  NS2D_CHECK(MatSetOptionsPrefix(N, "ns2d_N_"));
  NS2D_CHECK(MatViewFromOptions(N, nullptr, "-mat_view"));
  return N;
}

}  // namespace fsidoe::ns2d
