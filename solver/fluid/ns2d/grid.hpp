// Staggered (MAC) Cartesian grid of Harlow & Welch (1965), uniform spacing, distributed with PETSc DMDAs.
//
// Cell (i, j), 0 <= i < nx, 0 <= j < ny, holds the pressure at its centre, u on its east face and v on
// its north face: u(i, j) sits at x = x0 + (i + 1) hx, y = y0 + (j + 1/2) hy and v(i, j) at
// x = x0 + (i + 1/2) hx, y = y0 + (j + 1) hy. The velocity is one DMDA of two dofs (u, v), the pressure a
// DMDA of one dof with the same ownership ranges, so that a rank owns whole cells and the operators between
// them need no communication beyond one ghost layer.
//
// Each direction is periodic or closed by two boundaries. In a closed direction the faces on the east
// (north) boundary stay in the vectors as boundary values ("pinned" faces, not unknowns: zero on a wall,
// the outflow velocity on a free stream's outlet), the faces on the west (south) boundary are the DMDA's
// ghost points, and a tangential velocity enters through the ghost half a cell outside the boundary:
// the reflection u_ghost = 2 u_wall - u_inside at a wall or an inlet, the copy u_ghost = u_inside where
// the tangential gradient is zero (free-slip wall, outlet). The velocity DMDA has two ghost layers, for
// the upwind-biased convection.
//
// Free stream (GridSpec::free_stream): uniform inflow u = U, v = 0 through the west boundary, a
// convective outflow through the east one (see FractionalStep), and free-slip walls (v = 0, du/dy = 0)
// south and north unless y is periodic.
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
  // Lower-left corner of the domain [x0, x0 + lx] x [y0, y0 + ly].
  double x0 = 0, y0 = 0;
  bool periodic_x = false, periodic_y = false;
  WallVelocities walls;  // the no-slip walls' tangential velocities; unused on free-stream boundaries
  // Inflow west, outflow east at free_stream_u > 0 (x must not be periodic), free-slip walls south and
  // north (unless y is periodic).
  bool free_stream = false;
  double free_stream_u = 1;
};

// What closes the domain on one side.
enum class Boundary { periodic, wall, inflow, outflow, free_slip };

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
  // Whether u(i, j) is on a free stream's outlet: pinned, but its value is the outflow velocity, which
  // carries mass through the boundary and enters the divergence and the Laplacian of its neighbour.
  bool is_outflow(int component, int i) const {
    return component == 0 && spec_.free_stream && i == spec_.nx - 1;
  }
  Boundary west() const {
    return spec_.periodic_x ? Boundary::periodic : spec_.free_stream ? Boundary::inflow : Boundary::wall;
  }
  Boundary east() const {
    return spec_.periodic_x ? Boundary::periodic : spec_.free_stream ? Boundary::outflow : Boundary::wall;
  }
  Boundary south() const {
    return spec_.periodic_y ? Boundary::periodic : spec_.free_stream ? Boundary::free_slip : Boundary::wall;
  }
  Boundary north() const { return south(); }

  // The ghosted local form of a global velocity: neighbours' values, then the boundary ghosts (the normal
  // velocity on the west and south boundaries: zero, or U at an inlet; the reflection or the copy of
  // the tangential velocity; beyond an outlet, the outflow velocity and the copy of v).
  void velocity_to_local(Vec global, Vec local) const;

  // Position of face `component` of cell (i, j).
  double face_x(int component, int i) const { return spec_.x0 + (i + (component == 0 ? 1.0 : 0.5)) * hx(); }
  double face_y(int component, int j) const { return spec_.y0 + (j + (component == 1 ? 1.0 : 0.5)) * hy(); }
  // Centre of cell (i, j).
  double centre_x(int i) const { return spec_.x0 + (i + 0.5) * hx(); }
  double centre_y(int j) const { return spec_.y0 + (j + 0.5) * hy(); }

 private:
  GridSpec spec_;
  OwnedDM velocity_, pressure_;
};

}  // namespace fsidoe::ns2d
