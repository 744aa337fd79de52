# Not a ctest test: run by hand on a Release build, `build/bench/surrogates/surrogates_bench`.
# The scikit-learn peer needs Debian's python3-sklearn (run with /usr/bin/python3).
add_executable(surrogates_bench surrogates_bench.cpp)
target_link_libraries(surrogates_bench PRIVATE fsidoe_surrogates)
target_compile_definitions(surrogates_bench PRIVATE SKLEARN_PEER="${CMAKE_CURRENT_SOURCE_DIR}/sklearn_peer.py")
