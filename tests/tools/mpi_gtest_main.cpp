// GoogleTest main for tests of code that takes an MPI communicator.
#include <gtest/gtest.h>
#include <mpi.h>

#include "tests/tools/test_environment.hpp"

int main(int argc, char** argv) {
  prepare_test_environment();
  MPI_Init(&argc, &argv);
  ::testing::InitGoogleTest(&argc, argv);
  const int failed = RUN_ALL_TESTS();
  MPI_Finalize();
  return failed;
}
