# Each example is a standalone CMake project that consumes the installed package
# (find_package(gwot)); here they are also built in-tree against the gwot::gwot target.
add_subdirectory(sinkhorn_point_clouds)
add_subdirectory(assignment)
add_subdirectory(graph_matching)
add_subdirectory(graph_set)
