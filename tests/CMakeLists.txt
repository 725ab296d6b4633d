find_package(doctest REQUIRED)

# One executable for the library tests; each file holds the tests of one solver family.
add_executable(gwot_tests
  test_main.cpp
  test_assignment.cpp
  test_sinkhorn.cpp
  test_emd.cpp
)
target_link_libraries(gwot_tests PRIVATE gwot::gwot doctest::doctest gwot_build_flags)
add_test(NAME gwot_tests COMMAND gwot_tests)
