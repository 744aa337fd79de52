// The environment every test process and its children get: OpenMPI as root, and the faster ob1
// start-up (docs/architecture.md). Set in the test's main rather than through ctest properties, which drop
// all but the first element of a list-valued ENVIRONMENT under gtest_discover_tests.
#pragma once

#include <cstdlib>

inline void prepare_test_environment() {
  setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 0);
  setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 0);
  setenv("OMPI_MCA_pml", "ob1", 0);
  setenv("OMPI_MCA_btl", "self,vader", 0);
}
