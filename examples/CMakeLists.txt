# The examples: one CMake project that consumes the installed package (find_package(gwot) and
# the gwot::gwot target). Copy this folder anywhere and build it against an installed gwot:
#   cmake -S examples -B build-examples -DCMAKE_PREFIX_PATH=<prefix> && cmake --build build-examples
# The top-level build adds it too, with gwot::gwot already defined, so find_package is skipped.
# Each program lands in <build>/<name>/<name>, e.g. build-examples/graph_matching/graph_matching.
cmake_minimum_required(VERSION 3.20)
project(gwot_examples LANGUAGES CXX)
if(NOT TARGET gwot::gwot)
  find_package(gwot 0.1 CONFIG REQUIRED)
endif()
foreach(example sinkhorn_point_clouds assignment graph_matching graph_set)
  add_executable(${example} ${example}/main.cpp)
  target_link_libraries(${example} PRIVATE gwot::gwot)
  set_target_properties(${example} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/${example})
endforeach()
