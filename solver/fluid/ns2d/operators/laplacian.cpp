// Vector Laplacian on the staggered grid: the 5-point stencil on each velocity component (Harlow & Welch
// 1965). Next to a wall, the tangential component's ghost half a cell outside is the reflection
// 2 u_wall - u_inside: the -u_inside part folds into the diagonal, the 2 u_wall part goes to the wall
// terms; the normal component's wall neighbour is zero and drops out. At a free-slip wall or an outlet
// the tangential ghost is a copy (zero gradient) and folds into the diagonal the other way; the inlet's
// normal velocity goes to the wall terms, the outlet's is a column (a boundary value in the vector, not
// an unknown). On a stretched grid the three-point second derivative of each direction: V L is
// symmetric on the unknowns, V the product of the two mean distances of each face.
#include "solver/fluid/ns2d/operators/assembly.hpp"
#include "solver/fluid/ns2d/operators/operators.hpp"

namespace fsidoe::ns2d {

OwnedMat create_laplacian(const StaggeredGrid& grid, OwnedVec& wall_terms) {
  OwnedMat L = detail::create_operator_matrix(grid.velocity_dm(), grid.velocity_dm(), 5, "ns2d_L_");
  NS2D_CHECK(DMCreateGlobalVector(grid.velocity_dm(), wall_terms.out()));
  NS2D_CHECK(VecSet(wall_terms, 0));
  DMDALocalInfo v;
  NS2D_CHECK(DMDAGetLocalInfo(grid.velocity_dm(), &v));
  const GridSpec& s = grid.spec();
  PetscScalar*** b = nullptr;
  NS2D_CHECK(DMDAVecGetArrayDOF(grid.velocity_dm(), wall_terms, &b));
  for (PetscInt j = v.ys; j < v.ys + v.ym; ++j) {
    for (PetscInt i = v.xs; i < v.xs + v.xm; ++i) {
      for (int c = 0; c < 2; ++c) {
        const PetscInt row = detail::local_index(v, i, j, c);
        if (grid.is_pinned(c, i, j)) {
          // An explicit zero diagonal, so that shifts of L (the momentum matrix) find their entry.
          const PetscScalar zero = 0;
          detail::add_row(L, row, 1, &row, &zero);
          continue;
        }
        // Each neighbour's difference over their distance, over the mean of the two distances: the
        // three-point second derivative, second order on a smoothly stretched grid and 1/h^2 on a
        // uniform one. (Over the cell's own width instead, it is first order where the spacing has a
        // kink, at the edge of the uniform box.)
        const double to_west = grid.face_x(c, i) - grid.face_x(c, i - 1),
                     to_east = grid.face_x(c, i + 1) - grid.face_x(c, i),
                     to_south = grid.face_y(c, j) - grid.face_y(c, j - 1),
                     to_north = grid.face_y(c, j + 1) - grid.face_y(c, j);
        const double mean_x = 0.5 * (to_west + to_east), mean_y = 0.5 * (to_south + to_north);
        const double west = 1 / (to_west * mean_x), east = 1 / (to_east * mean_x),
                     south = 1 / (to_south * mean_y), north = 1 / (to_north * mean_y);
        PetscInt columns[5] = {row};
        PetscScalar values[5] = {-(west + east + south + north)};
        PetscInt count = 1;
        const struct {
          PetscInt i, j;
          double w;
        } neighbours[4] = {{i - 1, j, west}, {i + 1, j, east}, {i, j - 1, south}, {i, j + 1, north}};
        for (const auto& n : neighbours) {
          if (grid.is_unknown(c, n.i, n.j)) {
            columns[count] = detail::local_index(v, n.i, n.j, c);
            values[count++] = n.w;
            continue;
          }
          // The outlet's velocity is a value in the vector: a column like an unknown's.
          if (grid.is_outflow(c, n.i)) {
            columns[count] = detail::local_index(v, n.i, n.j, c);
            values[count++] = n.w;
            continue;
          }
          // Outside the domain or pinned: the neighbour is across a boundary. Tangential if the step is
          // across the component's own direction, in which case it is the ghost.
          const bool step_in_x = n.i != i;
          const Boundary side =
              step_in_x ? (n.i < i ? grid.west() : grid.east()) : (n.j < j ? grid.south() : grid.north());
          if (step_in_x == (c == 1)) {
            if (side == Boundary::outflow || side == Boundary::free_slip) {
              values[0] += n.w;  // zero gradient: the ghost copies the inside value
            } else {
              // Reflection about the wall's velocity (zero at an inlet).
              const double wall = side == Boundary::inflow ? 0.0
                                  : c == 0                 ? (n.j < j ? s.walls.south_u : s.walls.north_u)
                                                           : (n.i < i ? s.walls.west_v : s.walls.east_v);
              values[0] -= n.w;
              b[j][i][c] += 2 * n.w * wall;
            }
          } else if (side == Boundary::inflow) {
            b[j][i][c] += n.w * s.free_stream_u;  // the inlet's normal velocity
          }
        }
        detail::add_row(L, row, count, columns, values);
      }
    }
  }
  NS2D_CHECK(DMDAVecRestoreArrayDOF(grid.velocity_dm(), wall_terms, &b));
  detail::finish_operator_matrix(L);
  return L;
}

}  // namespace fsidoe::ns2d
