// GoogleTest main for the ns2d tests: PETSc (and with it MPI) initialized around the tests, which run
// under mpirun -np 2 and build their grids on both PETSC_COMM_WORLD and PETSC_COMM_SELF.
#include <gtest/gtest.h>
#include <petscsys.h>

#include "tests/tools/test_environment.hpp"

int main(int argc, char** argv) {
  prepare_test_environment();
  ::testing::InitGoogleTest(&argc, argv);
  if (PetscInitialize(&argc, &argv, nullptr, nullptr) != 0) return 1;
  // One report, rank 0's; the other ranks' failures still count through the exit code below.
  int rank = 0;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  if (rank != 0) {
    auto& listeners = ::testing::UnitTest::GetInstance()->listeners();
    delete listeners.Release(listeners.default_result_printer());
  }
  const int failed = RUN_ALL_TESTS();
  // Every rank's verdict: a failure on rank 1 alone must fail the run.
  int any_failed = 0;
  MPI_Allreduce(&failed, &any_failed, 1, MPI_INT, MPI_MAX, PETSC_COMM_WORLD);
  if (PetscFinalize() != 0) return 1;
  return any_failed;
}
