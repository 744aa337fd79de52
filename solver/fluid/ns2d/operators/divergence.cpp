// Divergence on the staggered grid (Harlow & Welch 1965): the net volume flux out of a cell through its
// four faces over the cell's area. Wall faces carry no flux (zero normal velocity), so they have no column.
#include "fluid/ns2d/operators/assembly.hpp"
#include "fluid/ns2d/operators/operators.hpp"

namespace fsidoe::ns2d {

OwnedMat create_divergence(const StaggeredGrid& grid) {
  OwnedMat D = detail::create_operator_matrix(grid.pressure_dm(), grid.velocity_dm(), 4, "ns2d_D_");
  DMDALocalInfo v, p;
  NS2D_CHECK(DMDAGetLocalInfo(grid.velocity_dm(), &v));
  NS2D_CHECK(DMDAGetLocalInfo(grid.pressure_dm(), &p));
  for (PetscInt j = p.ys; j < p.ys + p.ym; ++j) {
    for (PetscInt i = p.xs; i < p.xs + p.xm; ++i) {
      // East, west, north and south faces: (component, i, j, weight).
      const struct {
        int c;
        PetscInt i, j;
        PetscScalar w;
      } faces[4] = {{0, i, j, 1 / grid.hx()},
                    {0, i - 1, j, -1 / grid.hx()},
                    {1, i, j, 1 / grid.hy()},
                    {1, i, j - 1, -1 / grid.hy()}};
      PetscInt columns[4];
      PetscScalar values[4];
      PetscInt count = 0;
      for (const auto& f : faces) {
        if (!grid.is_unknown(f.c, f.i, f.j)) continue;
        columns[count] = detail::local_index(v, f.i, f.j, f.c);
        values[count++] = f.w;
      }
      detail::add_row(D, detail::local_index(p, i, j, 0), count, columns, values);
    }
  }
  detail::finish_operator_matrix(D);
  return D;
}

}  // namespace fsidoe::ns2d
