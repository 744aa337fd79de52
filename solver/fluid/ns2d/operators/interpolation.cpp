// Interpolation of the staggered velocity to Lagrangian markers with the regularized delta of Roma,
// Peskin & Berger (1999), as in the direct-forcing immersed boundary of Uhlmann (2005, J. Comput. Phys.
// 209): each marker takes the 3 x 3 faces of each component around it. Markers are rows, split over the
// ranks independently of the grid, so the columns are set by global (PETSc-ordered) indices: the grid's
// natural numbering mapped through the DMDA's application ordering. On a stretched grid the markers must
// stay in the uniform box, where the kernel's spacing is the grid's.
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <vector>

#include "solver/fluid/ns2d/operators/assembly.hpp"
#include "solver/fluid/ns2d/operators/operators.hpp"

namespace fsidoe::ns2d {

OwnedMat create_interpolation(const StaggeredGrid& grid, const Markers& markers) {
  const GridSpec& s = grid.spec();
  const double hx = grid.hx(), hy = grid.hy();
  // The uniform cells' west and south edges: the whole domain's unless stretched.
  const double box_x = grid.centre_x(grid.box_first_x()) - 0.5 * hx,
               box_y = grid.centre_y(grid.box_first_y()) - 0.5 * hy;
  const double box_lx = (grid.box_last_x() - grid.box_first_x() + 1) * hx,
               box_ly = (grid.box_last_y() - grid.box_first_y() + 1) * hy;
  for (const auto& m : markers) {
    const double x = m[0] - box_x, y = m[1] - box_y;
    const bool inside_x = s.periodic_x || (x >= 2 * hx && x <= box_lx - 2 * hx);
    const bool inside_y = s.periodic_y || (y >= 2 * hy && y <= box_ly - 2 * hy);
    if (inside_x && inside_y) continue;
    if (!grid.stretched())
      throw std::invalid_argument("ns2d interpolation: a marker lies within two cells of a wall");
    char text[240];
    std::snprintf(
        text, sizeof text,
        "ns2d interpolation: a marker at (%g, %g) is not two cells inside the uniform box [%g, %g] x "
        "[%g, %g]",
        m[0], m[1], box_x, box_x + box_lx, box_y, box_y + box_ly);
    throw std::invalid_argument(text);
  }
  const PetscInt rows = 2 * static_cast<PetscInt>(markers.size()), columns = 2 * s.nx * s.ny;
  PetscInt local_columns = 0;
  {
    OwnedVec v;
    NS2D_CHECK(DMCreateGlobalVector(grid.velocity_dm(), v.out()));
    NS2D_CHECK(VecGetLocalSize(v, &local_columns));
  }
  OwnedMat E;
  NS2D_CHECK(MatCreate(grid.comm(), E.out()));
  NS2D_CHECK(MatSetSizes(E, PETSC_DECIDE, local_columns, rows, columns));
  // Block size 2 both ways: a marker's (u, v) stay on one rank, and the marker vectors' strides are the
  // components (VecStrideSumAll then sums the x and the y forces apart).
  NS2D_CHECK(MatSetBlockSizes(E, 2, 2));
  NS2D_CHECK(MatSetType(E, MATAIJ));
  NS2D_CHECK(MatSetOptionsPrefix(E, "ns2d_E_"));
  // A marker's 9 faces may all belong to other ranks.
  NS2D_CHECK(MatSeqAIJSetPreallocation(E, 9, nullptr));
  NS2D_CHECK(MatMPIAIJSetPreallocation(E, 9, nullptr, 9, nullptr));
  PetscInt first = 0, last = 0;
  NS2D_CHECK(MatGetOwnershipRange(E, &first, &last));
  AO ordering = nullptr;
  NS2D_CHECK(DMDAGetAO(grid.velocity_dm(), &ordering));
  const auto wrap = [](int k, int n) { return ((k % n) + n) % n; };
  for (PetscInt row = first; row < last; ++row) {
    const int c = static_cast<int>(row % 2);
    // In grid spacings from the first cell's west and south edges, where the box's cells are uniform.
    const double mx = grid.box_first_x() + (markers[row / 2][0] - box_x) / hx,
                 my = grid.box_first_y() + (markers[row / 2][1] - box_y) / hy;
    // Face k of component c sits at (k + offset) h: the nearest one and its two neighbours.
    const double ox = c == 0 ? 1.0 : 0.5, oy = c == 1 ? 1.0 : 0.5;
    const int ci = static_cast<int>(std::lround(mx - ox)), cj = static_cast<int>(std::lround(my - oy));
    PetscInt cols[9];
    PetscScalar weights[9];
    PetscInt count = 0;
    for (int j = cj - 1; j <= cj + 1; ++j) {
      for (int i = ci - 1; i <= ci + 1; ++i) {
        const double w = roma_delta((i + ox) - mx) * roma_delta((j + oy) - my);
        if (w == 0) continue;
        cols[count] = (static_cast<PetscInt>(wrap(j, s.ny)) * s.nx + wrap(i, s.nx)) * 2 + c;
        weights[count++] = w;
      }
    }
    NS2D_CHECK(AOApplicationToPetsc(ordering, count, cols));
    NS2D_CHECK(MatSetValues(E, 1, &row, count, cols, weights, ADD_VALUES));
  }
  detail::finish_operator_matrix(E);
  return E;
}

}  // namespace fsidoe::ns2d
