# Not a ctest test: run by hand as root on a Release build, e.g. `build/bench/slurm/slurm_dispatch 50`.
# It starts its own one-node Slurm with tests/slurm/cluster.sh and stops it again.
add_executable(slurm_dispatch slurm_dispatch.cpp)
target_link_libraries(slurm_dispatch PRIVATE nlohmann_json::nlohmann_json SQLite::SQLite3)
target_compile_definitions(slurm_dispatch PRIVATE FSIDOE_BIN="$<TARGET_FILE:fsidoe>"
                                                  ZERO_WORK_SOLVER="$<TARGET_FILE:fsidoe-fault-solver>"
                                                  CLUSTER_SCRIPT="${CMAKE_SOURCE_DIR}/tests/slurm/cluster.sh")
add_dependencies(slurm_dispatch fsidoe fsidoe-fault-solver)
