#include "solver/fluid/ns2d/operators/assembly.hpp"

namespace fsidoe::ns2d::detail {

OwnedMat create_operator_matrix(DM row_dm, DM column_dm, PetscInt per_row, const char* prefix) {
  MPI_Comm comm = MPI_COMM_NULL;
  NS2D_CHECK(PetscObjectGetComm(reinterpret_cast<PetscObject>(row_dm), &comm));
  DMDALocalInfo rows, columns;
  NS2D_CHECK(DMDAGetLocalInfo(row_dm, &rows));
  NS2D_CHECK(DMDAGetLocalInfo(column_dm, &columns));
  OwnedMat A;
  NS2D_CHECK(MatCreateAIJ(comm, rows.xm * rows.ym * rows.dof, columns.xm * columns.ym * columns.dof,
                          rows.mx * rows.my * rows.dof, columns.mx * columns.my * columns.dof, per_row,
                          nullptr, per_row, nullptr, A.out()));
  NS2D_CHECK(MatSetOptionsPrefix(A, prefix));
  ISLocalToGlobalMapping row_map = nullptr, column_map = nullptr;
  NS2D_CHECK(DMGetLocalToGlobalMapping(row_dm, &row_map));
  NS2D_CHECK(DMGetLocalToGlobalMapping(column_dm, &column_map));
  NS2D_CHECK(MatSetLocalToGlobalMapping(A, row_map, column_map));
  return A;
}

void add_row(Mat A, PetscInt row, PetscInt count, const PetscInt* columns, const PetscScalar* values) {
  NS2D_CHECK(MatSetValuesLocal(A, 1, &row, count, columns, values, ADD_VALUES));
}

void finish_operator_matrix(Mat A) {
  NS2D_CHECK(MatAssemblyBegin(A, MAT_FINAL_ASSEMBLY));
  NS2D_CHECK(MatAssemblyEnd(A, MAT_FINAL_ASSEMBLY));
  NS2D_CHECK(MatViewFromOptions(A, nullptr, "-mat_view"));
}

}  // namespace fsidoe::ns2d::detail
