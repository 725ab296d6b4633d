find_package(doctest REQUIRED)

# One executable for the library tests; each file holds the tests of one solver family.
add_executable(gwot_tests
  test_main.cpp
  test_assignment.cpp
  test_sinkhorn.cpp
  test_emd.cpp
  test_gromov.cpp
  test_graph.cpp
)
target_link_libraries(gwot_tests PRIVATE gwot::gwot doctest::doctest gwot_build_flags)
add_test(NAME gwot_tests COMMAND gwot_tests)

# Where the yeast PPI benchmark data lives (tests that need it skip with a message when absent).
set(GWOT_PPI_DIR "${PROJECT_SOURCE_DIR}/../shared/data/ppi" CACHE PATH "Directory of the yeast PPI .mtx files")
target_compile_definitions(gwot_tests PRIVATE GWOT_PPI_DIR="${GWOT_PPI_DIR}")
