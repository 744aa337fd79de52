#include "fluid/ns2d/grid.hpp"

#include <stdexcept>

namespace fsidoe::ns2d {

StaggeredGrid::StaggeredGrid(MPI_Comm comm, const GridSpec& spec) : spec_(spec) {
  if (spec.nx < 3 || spec.ny < 3 || !(spec.lx > 0) || !(spec.ly > 0))
    throw std::invalid_argument("ns2d grid: at least 3 x 3 cells and positive lengths");
  if (spec.free_stream && spec.periodic_x)
    throw std::invalid_argument("ns2d grid: a free stream needs a non-periodic x direction");
  if (spec.free_stream && !(spec.free_stream_u > 0))
    throw std::invalid_argument("ns2d grid: the free stream must flow towards +x (free_stream_u > 0)");
  const DMBoundaryType bx = spec.periodic_x ? DM_BOUNDARY_PERIODIC : DM_BOUNDARY_GHOSTED;
  const DMBoundaryType by = spec.periodic_y ? DM_BOUNDARY_PERIODIC : DM_BOUNDARY_GHOSTED;
  // Box stencil: the convective flux of u through a cell corner needs the diagonal neighbour's v. Two
  // ghost layers: the upwind-biased convection reaches two faces upstream.
  NS2D_CHECK(DMDACreate2d(comm, bx, by, DMDA_STENCIL_BOX, spec.nx, spec.ny, PETSC_DECIDE, PETSC_DECIDE, 2, 2,
                          nullptr, nullptr, velocity_.out()));
  NS2D_CHECK(DMSetUp(velocity_));
  NS2D_CHECK(DMDASetFieldName(velocity_, 0, "u"));
  NS2D_CHECK(DMDASetFieldName(velocity_, 1, "v"));
  PetscInt px = 0, py = 0;
  NS2D_CHECK(DMDAGetInfo(velocity_, nullptr, nullptr, nullptr, nullptr, &px, &py, nullptr, nullptr, nullptr,
                         nullptr, nullptr, nullptr, nullptr));
  const PetscInt *lx = nullptr, *ly = nullptr;
  NS2D_CHECK(DMDAGetOwnershipRanges(velocity_, &lx, &ly, nullptr));
  NS2D_CHECK(
      DMDACreate2d(comm, bx, by, DMDA_STENCIL_BOX, spec.nx, spec.ny, px, py, 1, 1, lx, ly, pressure_.out()));
  NS2D_CHECK(DMSetUp(pressure_));
  NS2D_CHECK(DMDASetFieldName(pressure_, 0, "p"));
}

MPI_Comm StaggeredGrid::comm() const {
  MPI_Comm comm = MPI_COMM_NULL;
  NS2D_CHECK(PetscObjectGetComm(reinterpret_cast<PetscObject>(static_cast<DM>(velocity_)), &comm));
  return comm;
}

DMDALocalInfo StaggeredGrid::owned() const {
  DMDALocalInfo info;
  NS2D_CHECK(DMDAGetLocalInfo(velocity_, &info));
  return info;
}

bool StaggeredGrid::is_unknown(int component, int i, int j) const {
  const bool inside_x = spec_.periodic_x || (i >= 0 && i < spec_.nx);
  const bool inside_y = spec_.periodic_y || (j >= 0 && j < spec_.ny);
  return inside_x && inside_y && !is_pinned(component, i, j);
}

void StaggeredGrid::velocity_to_local(Vec global, Vec local) const {
  NS2D_CHECK(DMGlobalToLocalBegin(velocity_, global, INSERT_VALUES, local));
  NS2D_CHECK(DMGlobalToLocalEnd(velocity_, global, INSERT_VALUES, local));
  DMDALocalInfo g;
  NS2D_CHECK(DMDAGetLocalInfo(velocity_, &g));
  PetscScalar*** w = nullptr;
  NS2D_CHECK(DMDAVecGetArrayDOF(velocity_, local, &w));
  const WallVelocities& walls = spec_.walls;
  // The x boundaries first over the whole ghosted height, then the y boundaries over the whole ghosted
  // width: the corner ghosts then hold finite values, though no stencil reads them. The second layer
  // mirrors the second face inside: a reflection about the boundary value (zero for a wall's normal
  // component), or a copy where the gradient is zero.
  if (g.xs == 0) {
    for (PetscInt j = g.gys; j < g.gys + g.gym; ++j) {
      if (west() == Boundary::wall) {
        w[j][-1][0] = 0;
        w[j][-2][0] = -w[j][0][0];
        w[j][-1][1] = 2 * walls.west_v - w[j][0][1];
        w[j][-2][1] = 2 * walls.west_v - w[j][1][1];
      } else if (west() == Boundary::inflow) {
        w[j][-1][0] = w[j][-2][0] = spec_.free_stream_u;
        w[j][-1][1] = -w[j][0][1];
        w[j][-2][1] = -w[j][1][1];
      }
    }
  }
  if (g.xs + g.xm == g.mx) {
    for (PetscInt j = g.gys; j < g.gys + g.gym; ++j) {
      if (east() == Boundary::wall) {
        w[j][g.mx][0] = -w[j][g.mx - 2][0];
        w[j][g.mx][1] = 2 * walls.east_v - w[j][g.mx - 1][1];
        w[j][g.mx + 1][1] = 2 * walls.east_v - w[j][g.mx - 2][1];
      } else if (east() == Boundary::outflow) {
        w[j][g.mx][0] = w[j][g.mx - 1][0];
        w[j][g.mx][1] = w[j][g.mx + 1][1] = w[j][g.mx - 1][1];
      }
    }
  }
  if (g.ys == 0) {
    for (PetscInt i = g.gxs; i < g.gxs + g.gxm; ++i) {
      if (south() == Boundary::wall) {
        w[-1][i][1] = 0;
        w[-2][i][1] = -w[0][i][1];
        w[-1][i][0] = 2 * walls.south_u - w[0][i][0];
        w[-2][i][0] = 2 * walls.south_u - w[1][i][0];
      } else if (south() == Boundary::free_slip) {
        w[-1][i][1] = 0;
        w[-2][i][1] = -w[0][i][1];
        w[-1][i][0] = w[0][i][0];
        w[-2][i][0] = w[1][i][0];
      }
    }
  }
  if (g.ys + g.ym == g.my) {
    for (PetscInt i = g.gxs; i < g.gxs + g.gxm; ++i) {
      if (north() == Boundary::wall) {
        w[g.my][i][1] = -w[g.my - 2][i][1];
        w[g.my][i][0] = 2 * walls.north_u - w[g.my - 1][i][0];
        w[g.my + 1][i][0] = 2 * walls.north_u - w[g.my - 2][i][0];
      } else if (north() == Boundary::free_slip) {
        w[g.my][i][1] = -w[g.my - 2][i][1];
        w[g.my][i][0] = w[g.my - 1][i][0];
        w[g.my + 1][i][0] = w[g.my - 2][i][0];
      }
    }
  }
  NS2D_CHECK(DMDAVecRestoreArrayDOF(velocity_, local, &w));
}

}  // namespace fsidoe::ns2d
