// The environment every test process and its children get: OpenMPI as root, the faster ob1 start-up
// (docs/architecture.md), and the build tree's data directory (share/fsidoe), which a test binary outside
// bin/ cannot find from its own path (engine/install/data_dir.hpp). Set in the test's main rather than
// through ctest properties, which drop all but the first element of a list-valued ENVIRONMENT under
// gtest_discover_tests.
#pragma once

#include <cstdlib>

inline void prepare_test_environment() {
  setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 0);
  setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 0);
  setenv("OMPI_MCA_pml", "ob1", 0);
  setenv("OMPI_MCA_btl", "self,vader", 0);
  setenv("FSIDOE_DATA_DIR", FSIDOE_BUILD_DATA_DIR, 1);
}
