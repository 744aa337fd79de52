// What the assembled operators share: a parallel AIJ matrix between two of the grid's DMDAs, set by the
// DMDAs' ghosted local indices, so that a stencil reaching into a neighbour's cells or across a
// periodic boundary is written as in the serial case.
#pragma once

#include "solver/fluid/ns2d/petsc.hpp"

namespace fsidoe::ns2d::detail {

// Rows on `row_dm`'s vectors, columns on `column_dm`'s, with room for `per_row` entries a row (in the
// diagonal block and again in the off-diagonal block), named by the options prefix `prefix`.
OwnedMat create_operator_matrix(DM row_dm, DM column_dm, PetscInt per_row, const char* prefix);

// Index of dof `c` of point (i, j) in the ghosted local numbering of the DMDA described by `g`.
inline PetscInt local_index(const DMDALocalInfo& g, PetscInt i, PetscInt j, PetscInt c) {
  return ((j - g.gys) * g.gxm + (i - g.gxs)) * g.dof + c;
}

// Adds one row (local indices); entries into the same column add up, which a periodic direction of
// three cells needs.
void add_row(Mat A, PetscInt row, PetscInt count, const PetscInt* columns, const PetscScalar* values);

// Final assembly, then the matrix shown if its -<prefix>mat_view option asks for it.
void finish_operator_matrix(Mat A);

}  // namespace fsidoe::ns2d::detail
