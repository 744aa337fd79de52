// Staggered (MAC) Cartesian grid of Harlow & Welch (1965), uniform spacing, distributed with PETSc DMDAs.
//
// Cell (i, j), 0 <= i < nx, 0 <= j < ny, holds the pressure at its centre, u on its east face and v on
// its north face: u(i, j) sits at x = (i + 1) hx, y = (j + 1/2) hy and v(i, j) at x = (i + 1/2) hx,
// y = (j + 1) hy. The velocity is one DMDA of two dofs (u, v), the pressure a DMDA of one dof with the
// same ownership ranges, so that a rank owns whole cells and the operators between them need no
// communication beyond one ghost layer.
//
// Each direction is periodic or closed by two no-slip walls. In a closed direction the faces on the east
// (north) wall stay in the vectors with the wall's zero normal velocity ("pinned" faces, not unknowns),
// the faces on the west (south) wall are the DMDA's ghost points, and a wall's tangential velocity enters
// through the reflection u_ghost = 2 u_wall - u_inside of the ghost half a cell outside the wall. The
// velocity DMDA has two ghost layers, for the upwind-biased convection.
#pragma once

#include <mpi.h>

#include "fluid/ns2d/petsc.hpp"

namespace fsidoe::ns2d {

// Tangential velocities of the walls (u along the south and north walls, v along the west and east ones).
struct WallVelocities {
  double west_v = 0, east_v = 0, south_u = 0, north_u = 0;
};

struct GridSpec {
  int nx = 0, ny = 0;
  double lx = 1, ly = 1;
  bool periodic_x = false, periodic_y = false;
  WallVelocities walls;
};

class StaggeredGrid {
 public:
  StaggeredGrid(MPI_Comm comm, const GridSpec& spec);

  const GridSpec& spec() const { return spec_; }
  double hx() const { return spec_.lx / spec_.nx; }
  double hy() const { return spec_.ly / spec_.ny; }
  MPI_Comm comm() const;
  DM velocity_dm() const { return velocity_; }
  DM pressure_dm() const { return pressure_; }
  // The cells this rank owns: [xs, xs + xm) x [ys, ys + ym).
  DMDALocalInfo owned() const;

  // Whether face `component` (0: u, 1: v) of cell (i, j) is a velocity unknown: inside the domain
  // (any index in a periodic direction) and not pinned on an east or north wall.
  bool is_unknown(int component, int i, int j) const;
  bool is_pinned(int component, int i, int j) const {
    return component == 0 ? !spec_.periodic_x && i == spec_.nx - 1 : !spec_.periodic_y && j == spec_.ny - 1;
  }

  // The ghosted local form of a global velocity: neighbours' values, then the wall ghosts (zero normal
  // velocity on the west and south walls, the reflection for the tangential velocity).
  void velocity_to_local(Vec global, Vec local) const;

  // Position of face `component` of cell (i, j).
  double face_x(int component, int i) const { return (i + (component == 0 ? 1.0 : 0.5)) * hx(); }
  double face_y(int component, int j) const { return (j + (component == 1 ? 1.0 : 0.5)) * hy(); }

 private:
  GridSpec spec_;
  OwnedDM velocity_, pressure_;
};

}  // namespace fsidoe::ns2d
