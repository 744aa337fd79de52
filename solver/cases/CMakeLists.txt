add_library(fsidoe_cases plunging_airfoil.cpp ns2d_fluid.cpp runner.cpp)
target_include_directories(fsidoe_cases PUBLIC ${CMAKE_SOURCE_DIR}/solver)
target_link_libraries(fsidoe_cases PUBLIC fsidoe_solver_io fsidoe_structure fsidoe_coupling fsidoe_panel2d
                                          fsidoe_ns2d fsidoe_nondim MPI::MPI_CXX)
