# Not a ctest test: run by hand in a Release build (see fsi_ns2d_bench.cpp).
add_executable(fsi_ns2d_bench fsi_ns2d_bench.cpp)
target_link_libraries(fsi_ns2d_bench PRIVATE fsidoe_cases_ns2d CLI11::CLI11 MPI::MPI_CXX)
target_compile_definitions(fsi_ns2d_bench PRIVATE FSIDOE_TEST_DATA_DIR="${FSIDOE_TEST_DATA_DIR}")
