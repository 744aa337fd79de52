// Staggered (MAC) Cartesian grid of Harlow & Welch (1965), uniform or stretched, distributed with PETSc
// DMDAs.
//
// Cell (i, j), 0 <= i < nx, 0 <= j < ny, holds the pressure at its centre, u on its east face and v on
// its north face: on a uniform grid u(i, j) sits at x = x0 + (i + 1) hx, y = y0 + (j + 1/2) hy and
// v(i, j) at x = x0 + (i + 1/2) hx, y = y0 + (j + 1) hy (face_x, face_y in general). The velocity is one DMDA
// of two dofs (u, v), the pressure a DMDA of one dof with the same ownership ranges, so that a rank owns
// whole cells and the operators between them need no communication beyond one ghost layer.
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
// south and north unless y is periodic. GridSpec::free_slip makes every wall free-slip instead.
//
// Stretching (GridSpec::stretch_x, stretch_y): uniform cells of spacing h over a box around the body,
// widths growing geometrically by a ratio per cell from the box to the domain's ends (scaled down
// together so that they end there exactly). A direction's cell widths, centres and faces, ghosts
// included (mirrored at a boundary, wrapped in a periodic direction), are in the grid's tables.
#pragma once

#include <mpi.h>

#include <vector>

#include "solver/fluid/ns2d/petsc.hpp"

namespace fsidoe::ns2d {

// Tangential velocities of the walls (u along the south and north walls, v along the west and east ones).
struct WallVelocities {
  double west_v = 0, east_v = 0, south_u = 0, north_u = 0;
};

// A stretched direction: uniform cells of spacing h over [box_lo, box_hi] (absolute coordinates, a whole
// number of cells), widths growing by `ratio` per cell outwards. h = 0: uniform, n cells over the length.
struct Stretching {
  double h = 0, box_lo = 0, box_hi = 0, ratio = 1.05;
};

struct GridSpec {
  int nx = 0, ny = 0;  // cells; set by the grid in a stretched direction
  double lx = 1, ly = 1;
  // Lower-left corner of the domain [x0, x0 + lx] x [y0, y0 + ly].
  double x0 = 0, y0 = 0;
  bool periodic_x = false, periodic_y = false;
  WallVelocities walls;  // the no-slip walls' tangential velocities; unused on free-stream boundaries
  // Inflow west, outflow east at free_stream_u > 0 (x must not be periodic), free-slip walls south and
  // north (unless y is periodic).
  bool free_stream = false;
  double free_stream_u = 1;
  bool free_slip = false;  // walls free-slip (zero normal velocity and tangential stress), not no-slip
  Stretching stretch_x, stretch_y;  // only in a non-periodic direction
};

// What closes the domain on one side.
enum class Boundary { periodic, wall, inflow, outflow, free_slip };

class StaggeredGrid {
 public:
  StaggeredGrid(MPI_Comm comm, const GridSpec& spec);

  // The specification, with the cell counts of stretched directions filled in.
  const GridSpec& spec() const { return spec_; }
  // The spacing of the uniform cells (those of the box in a stretched direction).
  double hx() const { return hx_; }
  double hy() const { return hy_; }
  bool stretched() const { return spec_.stretch_x.h > 0 || spec_.stretch_y.h > 0; }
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
    return spec_.periodic_x ? Boundary::periodic : spec_.free_stream ? Boundary::inflow : wall();
  }
  Boundary east() const {
    return spec_.periodic_x ? Boundary::periodic : spec_.free_stream ? Boundary::outflow : wall();
  }
  Boundary south() const {
    return spec_.periodic_y ? Boundary::periodic : spec_.free_stream ? Boundary::free_slip : wall();
  }
  Boundary north() const { return south(); }

  // The ghosted local form of a global velocity: neighbours' values, then the boundary ghosts (the normal
  // velocity on the west and south boundaries: zero, or U at an inlet; the reflection or the copy of
  // the tangential velocity; beyond an outlet, the outflow velocity and the copy of v).
  void velocity_to_local(Vec global, Vec local) const;

  // Geometry, for -kGhosts <= i < n + kGhosts: the width of cell i, the x of its centre and of its east
  // face (where u(i, j) sits); likewise in y (v(i, j) on the north face).
  static constexpr int kGhosts = 3;
  double dx(int i) const { return x_.width[i + kGhosts]; }
  double dy(int j) const { return y_.width[j + kGhosts]; }
  double centre_x(int i) const { return x_.centre[i + kGhosts]; }
  double centre_y(int j) const { return y_.centre[j + kGhosts]; }
  double east_x(int i) const { return x_.centre[i + kGhosts] + 0.5 * x_.width[i + kGhosts]; }
  double north_y(int j) const { return y_.centre[j + kGhosts] + 0.5 * y_.width[j + kGhosts]; }
  // Position of face `component` of cell (i, j).
  double face_x(int component, int i) const { return component == 0 ? east_x(i) : centre_x(i); }
  double face_y(int component, int j) const { return component == 1 ? north_y(j) : centre_y(j); }
  // The cells of uniform spacing, [box_first, box_last] in each direction (all of a uniform direction).
  int box_first_x() const { return x_.box_first; }
  int box_last_x() const { return x_.box_last; }
  int box_first_y() const { return y_.box_first; }
  int box_last_y() const { return y_.box_last; }

 private:
  // One direction's cells, ghosts included.
  struct Axis {
    std::vector<double> width, centre;
    int box_first = 0, box_last = 0;
  };
  static Axis make_axis(int& n, double origin, double length, bool periodic, const Stretching& stretch,
                        const char* name);
  Boundary wall() const { return spec_.free_slip ? Boundary::free_slip : Boundary::wall; }

  GridSpec spec_;
  Axis x_, y_;
  double hx_ = 0, hy_ = 0;
  OwnedDM velocity_, pressure_;
};

}  // namespace fsidoe::ns2d
