cmake_minimum_required(VERSION 3.20)
project(gwot VERSION 0.1.0
        DESCRIPTION "Optimal transport on graphs: Sinkhorn, Gromov-Wasserstein, exact OT, assignment"
        LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(GWOT_BUILD_TESTS "Build the doctest test suite" ON)
option(GWOT_BUILD_BENCHMARKS "Build the Google Benchmark suites and peer drivers" ON)
option(GWOT_BUILD_APP "Build spd_app (the SPD pipeline)" ON)
option(GWOT_BUILD_EXAMPLES "Build the examples in-tree" ON)
option(GWOT_NATIVE "Compile for this machine's CPU (-march=native); turn OFF for packaging" ON)
option(GWOT_WERROR "Treat compiler warnings as errors (CI builds)" OFF)
set(GWOT_SANITIZE "" CACHE STRING "Sanitizers to build with, e.g. address,undefined")
option(GWOT_FUZZ "Build the libFuzzer targets of tests/fuzz (clang only; docs/reliability.md)" OFF)

include(GwotCompilerFlags)
include(GwotCompileTime)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED COMPONENTS CXX)

add_subdirectory(libgwot)

if(GWOT_BUILD_APP)
  add_subdirectory(spd_app)
endif()
if(GWOT_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(GWOT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(GWOT_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

option(GWOT_BUILD_PYTHON "Build the Python module (pybind11)" ON)
if(GWOT_BUILD_PYTHON)
  add_subdirectory(libgwot/python)
endif()
