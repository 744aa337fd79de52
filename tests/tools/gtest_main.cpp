// GoogleTest main for every unit test executable that does not need MPI.
#include <gtest/gtest.h>

#include "tests/tools/test_environment.hpp"

int main(int argc, char** argv) {
  prepare_test_environment();
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
