find_package(benchmark REQUIRED)

add_executable(bench_sinkhorn bench_sinkhorn.cpp)
target_link_libraries(bench_sinkhorn PRIVATE gwot::gwot benchmark::benchmark_main gwot_build_flags)

add_executable(bench_assignment bench_assignment.cpp)
target_link_libraries(bench_assignment PRIVATE gwot::gwot benchmark::benchmark_main gwot_build_flags)

add_executable(bench_emd bench_emd.cpp)
target_link_libraries(bench_emd PRIVATE gwot::gwot benchmark::benchmark_main gwot_build_flags)

add_executable(bench_gromov bench_gromov.cpp)
target_link_libraries(bench_gromov PRIVATE gwot::gwot benchmark::benchmark_main gwot_build_flags)

add_executable(bench_graph_matching bench_graph_matching.cpp)
target_link_libraries(bench_graph_matching PRIVATE gwot::gwot benchmark::benchmark_main gwot_build_flags)

add_executable(bench_batched bench_batched.cpp)
target_link_libraries(bench_batched PRIVATE gwot::gwot benchmark::benchmark_main gwot_build_flags)

add_subdirectory(peers)
