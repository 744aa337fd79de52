// Divergence on the staggered grid (Harlow & Welch 1965): the net volume flux out of a cell through its
// four faces over the cell's area. Wall faces carry no flux (zero normal velocity), so they have no column;
// a free stream's outlet faces carry the outflow (a column on their boundary value), its inlet the
// uniform inflow (a constant, in `inflow_terms`). On a stretched grid the widths are the cell's own.
#include "solver/fluid/ns2d/operators/assembly.hpp"
#include "solver/fluid/ns2d/operators/operators.hpp"

namespace fsidoe::ns2d {

OwnedMat create_divergence(const StaggeredGrid& grid, OwnedVec& inflow_terms) {
  OwnedMat D = detail::create_operator_matrix(grid.pressure_dm(), grid.velocity_dm(), 4, "ns2d_D_");
  NS2D_CHECK(DMCreateGlobalVector(grid.pressure_dm(), inflow_terms.out()));
  NS2D_CHECK(VecSet(inflow_terms, 0));
  PetscScalar** inflow = nullptr;
  NS2D_CHECK(DMDAVecGetArray(grid.pressure_dm(), inflow_terms, &inflow));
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
      } faces[4] = {{0, i, j, 1 / grid.dx(i)},
                    {0, i - 1, j, -1 / grid.dx(i)},
                    {1, i, j, 1 / grid.dy(j)},
                    {1, i, j - 1, -1 / grid.dy(j)}};
      PetscInt columns[4];
      PetscScalar values[4];
      PetscInt count = 0;
      for (const auto& f : faces) {
        if (f.i < 0 && grid.west() == Boundary::inflow) inflow[j][i] += f.w * grid.spec().free_stream_u;
        if (!grid.is_unknown(f.c, f.i, f.j) && !grid.is_outflow(f.c, f.i)) continue;
        columns[count] = detail::local_index(v, f.i, f.j, f.c);
        values[count++] = f.w;
      }
      detail::add_row(D, detail::local_index(p, i, j, 0), count, columns, values);
    }
  }
  NS2D_CHECK(DMDAVecRestoreArray(grid.pressure_dm(), inflow_terms, &inflow));
  detail::finish_operator_matrix(D);
  return D;
}

}  // namespace fsidoe::ns2d
