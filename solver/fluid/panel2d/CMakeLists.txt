add_library(fsidoe_panel2d panel2d.cpp frozen_wake.cpp)
target_include_directories(fsidoe_panel2d PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(fsidoe_panel2d PUBLIC Eigen3::Eigen MPI::MPI_CXX)
