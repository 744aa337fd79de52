#include "solver/fluid/ns2d/grid.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace fsidoe::ns2d {

namespace {

// Widths growing from h by `ratio` per cell until they cover `distance`, then scaled to end there
// exactly (the scale lies between 1/ratio and 1, so the growth stays within the ratio's bounds but for
// the first cell).
std::vector<double> growing_widths(double h, double ratio, double distance) {
  std::vector<double> widths;
  double sum = 0, w = h;
  while (sum < distance * (1 - 1e-12)) {
    w *= ratio;
    widths.push_back(w);
    sum += w;
  }
  for (double& x : widths) x *= distance / sum;
  return widths;
}

}  // namespace

StaggeredGrid::Axis StaggeredGrid::make_axis(int& n, double origin, double length, bool periodic,
                                             const Stretching& stretch, const char* name) {
  // Edges of the cells 0..n (the west/south edge of cell i is edges[i]).
  std::vector<double> edges;
  Axis axis;
  if (stretch.h == 0) {
    if (n < 3) throw std::invalid_argument("ns2d grid: at least 3 x 3 cells and positive lengths");
    for (int i = 0; i <= n; ++i) edges.push_back(origin + i * length / n);
    axis.box_first = 0;
    axis.box_last = n - 1;
  } else {
    const std::string where = std::string("ns2d grid: the stretching in ") + name;
    if (periodic) throw std::invalid_argument(where + " needs a non-periodic direction");
    if (!(stretch.h > 0) || !(stretch.ratio >= 1))
      throw std::invalid_argument(where + " needs h > 0 and a ratio >= 1");
    const double box = stretch.box_hi - stretch.box_lo;
    const int cells = static_cast<int>(std::lround(box / stretch.h));
    if (!(stretch.box_lo >= origin && stretch.box_hi <= origin + length) || cells < 1 ||
        std::abs(cells * stretch.h - box) > 1e-9 * box)
      throw std::invalid_argument(where +
                                  ": the box must lie in the domain and hold a whole number of cells");
    const std::vector<double> before = growing_widths(stretch.h, stretch.ratio, stretch.box_lo - origin),
                              after =
                                  growing_widths(stretch.h, stretch.ratio, origin + length - stretch.box_hi);
    edges.push_back(origin);
    for (auto w = before.rbegin(); w != before.rend(); ++w) edges.push_back(edges.back() + *w);
    edges.back() = stretch.box_lo;
    for (int i = 1; i <= cells; ++i) edges.push_back(stretch.box_lo + i * stretch.h);
    for (const double w : after) edges.push_back(edges.back() + w);
    edges.back() = origin + length;
    n = static_cast<int>(edges.size()) - 1;
    axis.box_first = static_cast<int>(before.size());
    axis.box_last = axis.box_first + cells - 1;
  }
  // Ghost cells: the mirror images of the first and last cells at a boundary, the other end's across a
  // periodic one.
  const auto width = [&](int i) {
    if (i >= 0 && i < n) return edges[i + 1] - edges[i];
    if (periodic) {
      const int k = ((i % n) + n) % n;
      return edges[k + 1] - edges[k];
    }
    const int k = i < 0 ? -1 - i : 2 * n - 1 - i;
    return edges[k + 1] - edges[k];
  };
  axis.width.resize(n + 2 * kGhosts);
  axis.centre.resize(n + 2 * kGhosts);
  for (int i = -kGhosts; i < n + kGhosts; ++i) axis.width[i + kGhosts] = width(i);
  for (int i = 0; i < n; ++i) axis.centre[i + kGhosts] = 0.5 * (edges[i] + edges[i + 1]);
  double west = edges[0], east = edges[n];
  for (int k = 1; k <= kGhosts; ++k) {
    axis.centre[-k + kGhosts] = west - 0.5 * width(-k);
    west -= width(-k);
    axis.centre[n - 1 + k + kGhosts] = east + 0.5 * width(n - 1 + k);
    east += width(n - 1 + k);
  }
  return axis;
}

StaggeredGrid::StaggeredGrid(MPI_Comm comm, const GridSpec& spec) : spec_(spec) {
  if (!(spec.lx > 0) || !(spec.ly > 0))
    throw std::invalid_argument("ns2d grid: at least 3 x 3 cells and positive lengths");
  x_ = make_axis(spec_.nx, spec.x0, spec.lx, spec.periodic_x, spec.stretch_x, "x");
  y_ = make_axis(spec_.ny, spec.y0, spec.ly, spec.periodic_y, spec.stretch_y, "y");
  hx_ = spec.stretch_x.h > 0 ? spec.stretch_x.h : spec.lx / spec_.nx;
  hy_ = spec.stretch_y.h > 0 ? spec.stretch_y.h : spec.ly / spec_.ny;
  if (spec.free_stream && spec.periodic_x)
    throw std::invalid_argument("ns2d grid: a free stream needs a non-periodic x direction");
  if (spec.free_stream && !(spec.free_stream_u > 0))
    throw std::invalid_argument("ns2d grid: the free stream must flow towards +x (free_stream_u > 0)");
  const DMBoundaryType bx = spec.periodic_x ? DM_BOUNDARY_PERIODIC : DM_BOUNDARY_GHOSTED;
  const DMBoundaryType by = spec.periodic_y ? DM_BOUNDARY_PERIODIC : DM_BOUNDARY_GHOSTED;
  // Box stencil: the convective flux of u through a cell corner needs the diagonal neighbour's v. Two
  // ghost layers: the upwind-biased convection reaches two faces upstream.
  NS2D_CHECK(DMDACreate2d(comm, bx, by, DMDA_STENCIL_BOX, spec_.nx, spec_.ny, PETSC_DECIDE, PETSC_DECIDE, 2,
                          2, nullptr, nullptr, velocity_.out()));
  NS2D_CHECK(DMSetUp(velocity_));
  NS2D_CHECK(DMDASetFieldName(velocity_, 0, "u"));
  NS2D_CHECK(DMDASetFieldName(velocity_, 1, "v"));
  PetscInt px = 0, py = 0;
  NS2D_CHECK(DMDAGetInfo(velocity_, nullptr, nullptr, nullptr, nullptr, &px, &py, nullptr, nullptr, nullptr,
                         nullptr, nullptr, nullptr, nullptr));
  const PetscInt *lx = nullptr, *ly = nullptr;
  NS2D_CHECK(DMDAGetOwnershipRanges(velocity_, &lx, &ly, nullptr));
  NS2D_CHECK(DMDACreate2d(comm, bx, by, DMDA_STENCIL_BOX, spec_.nx, spec_.ny, px, py, 1, 1, lx, ly,
                          pressure_.out()));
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
      } else if (west() == Boundary::free_slip) {
        w[j][-1][0] = 0;
        w[j][-2][0] = -w[j][0][0];
        w[j][-1][1] = w[j][0][1];
        w[j][-2][1] = w[j][1][1];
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
      } else if (east() == Boundary::free_slip) {
        w[j][g.mx][0] = -w[j][g.mx - 2][0];
        w[j][g.mx][1] = w[j][g.mx - 1][1];
        w[j][g.mx + 1][1] = w[j][g.mx - 2][1];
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
