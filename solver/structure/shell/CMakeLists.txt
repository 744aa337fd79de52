add_library(fsidoe_shell triangle_quadrature.cpp dkt_plate.cpp opt_membrane.cpp flat_shell_triangle.cpp
                         shell_mesh.cpp boundary_conditions.cpp shell_assembly.cpp linear_shell.cpp
                         rotating_frame.cpp rotating_frame_shell.cpp corotational_shell.cpp
                         corotational_frame_shell.cpp)
target_link_libraries(fsidoe_shell PUBLIC fsidoe_structure)
