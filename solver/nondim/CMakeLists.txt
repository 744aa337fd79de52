add_library(fsidoe_nondim nondim.cpp)
target_include_directories(fsidoe_nondim PUBLIC ${CMAKE_SOURCE_DIR})
