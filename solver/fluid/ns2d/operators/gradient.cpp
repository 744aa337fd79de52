// Pressure gradient on the staggered grid (Harlow & Welch 1965): the difference of the two cell-centre
// pressures on either side of a face over their distance, so that it is minus the transpose of the
// divergence (up to the cells' and the faces' volumes on a stretched grid).
#include "solver/fluid/ns2d/operators/assembly.hpp"
#include "solver/fluid/ns2d/operators/operators.hpp"

namespace fsidoe::ns2d {

OwnedMat create_gradient(const StaggeredGrid& grid) {
  OwnedMat G = detail::create_operator_matrix(grid.velocity_dm(), grid.pressure_dm(), 2, "ns2d_G_");
  DMDALocalInfo v, p;
  NS2D_CHECK(DMDAGetLocalInfo(grid.velocity_dm(), &v));
  NS2D_CHECK(DMDAGetLocalInfo(grid.pressure_dm(), &p));
  for (PetscInt j = v.ys; j < v.ys + v.ym; ++j) {
    for (PetscInt i = v.xs; i < v.xs + v.xm; ++i) {
      // Over the distance between the two centres.
      const double gx = 1 / (grid.centre_x(i + 1) - grid.centre_x(i)),
                   gy = 1 / (grid.centre_y(j + 1) - grid.centre_y(j));
      const PetscScalar sx[2] = {-gx, gx}, sy[2] = {-gy, gy};
      // A pinned face keeps its wall value: no pressure force on it.
      if (!grid.is_pinned(0, i, j)) {
        const PetscInt columns[2] = {detail::local_index(p, i, j, 0), detail::local_index(p, i + 1, j, 0)};
        detail::add_row(G, detail::local_index(v, i, j, 0), 2, columns, sx);
      }
      if (!grid.is_pinned(1, i, j)) {
        const PetscInt columns[2] = {detail::local_index(p, i, j, 0), detail::local_index(p, i, j + 1, 0)};
        detail::add_row(G, detail::local_index(v, i, j, 1), 2, columns, sy);
      }
    }
  }
  detail::finish_operator_matrix(G);
  return G;
}

}  // namespace fsidoe::ns2d
