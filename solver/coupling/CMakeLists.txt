add_library(fsidoe_coupling constant_relaxation.cpp aitken.cpp iqn_ils.cpp impl/filtered_qr.cpp fixed_point.cpp
                            config/coupling_config.cpp)
target_include_directories(fsidoe_coupling PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(fsidoe_coupling PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json fsidoe_json_reader)
