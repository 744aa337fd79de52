# The Slurm executor's tests against a real one-node Slurm on loopback (label "slurm"). The fixture
# slurm_cluster starts it with cluster.sh (munged, slurmctld, slurmd) before the first test that needs it
# and stops its daemons by pid after the last one, also when tests fail. They run as root.
# The cluster lives in a short /tmp path per build tree (munge's socket path must stay under 108 bytes).
string(MD5 build_hash "${CMAKE_BINARY_DIR}")
string(SUBSTRING "${build_hash}" 0 10 build_hash)
set(cluster_dir "/tmp/fsidoe-slurm-${build_hash}")
set(cluster_env "SLURM_CONF=${cluster_dir}/slurm.conf")

add_test(NAME slurm_cluster_start COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cluster.sh start ${cluster_dir})
add_test(NAME slurm_cluster_stop COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cluster.sh stop ${cluster_dir})
set_tests_properties(slurm_cluster_start PROPERTIES FIXTURES_SETUP slurm_cluster LABELS slurm TIMEOUT 90)
set_tests_properties(slurm_cluster_stop PROPERTIES FIXTURES_CLEANUP slurm_cluster LABELS slurm TIMEOUT 30)

add_executable(slurm_mpi_ranks mpi_ranks.cpp)
target_link_libraries(slurm_mpi_ranks PRIVATE MPI::MPI_CXX)
add_test(NAME slurm_smoke COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/smoke.sh $<TARGET_FILE:slurm_mpi_ranks>)
set_tests_properties(slurm_smoke PROPERTIES FIXTURES_REQUIRED slurm_cluster RESOURCE_LOCK slurm_cluster
                                            ENVIRONMENT "${cluster_env}" LABELS slurm TIMEOUT 60)

# The campaigns run the real fsidoe through the integration tests' harness.
add_executable(slurm_test slurm_test.cpp ${CMAKE_SOURCE_DIR}/tests/integration/harness.cpp
                          ${CMAKE_SOURCE_DIR}/tests/tools/gtest_main.cpp)
target_link_libraries(slurm_test PRIVATE GTest::gtest nlohmann_json::nlohmann_json SQLite::SQLite3)
target_compile_definitions(slurm_test PRIVATE FSIDOE_BIN="$<TARGET_FILE:fsidoe>"
                                              FAULT_SOLVER="$<TARGET_FILE:fsidoe-fault-solver>"
                                              FSI_SOLVE="$<TARGET_FILE:fsi-solve>"
                                              FSIDOE_SLURM_CONF="${cluster_dir}/slurm.conf"
                                              CLUSTER_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/cluster.sh"
                                              CLUSTER_DIR="${cluster_dir}")
if(FSIDOE_LONG_TESTS)
  target_compile_definitions(slurm_test PRIVATE FSIDOE_LONG_TESTS=1)
endif()
add_dependencies(slurm_test fsidoe fsidoe-fault-solver fsi-solve)
gtest_discover_tests(slurm_test DISCOVERY_TIMEOUT 60 DISCOVERY_MODE PRE_TEST
                     PROPERTIES LABELS slurm FIXTURES_REQUIRED slurm_cluster RESOURCE_LOCK slurm_cluster TIMEOUT 240)
