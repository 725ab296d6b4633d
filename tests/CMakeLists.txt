find_package(doctest REQUIRED)

# One executable for the library tests; each file holds the tests of one solver family.
add_executable(gwot_tests
  test_main.cpp
  test_assignment.cpp
  test_sinkhorn.cpp
  test_emd.cpp
  test_gromov.cpp
  test_graph.cpp
  test_batched.cpp
)
target_link_libraries(gwot_tests PRIVATE gwot::gwot doctest::doctest gwot_build_flags)
# The library's internal test hooks (libgwot/src/*_test_hooks.hpp), not installed.
target_include_directories(gwot_tests PRIVATE ${PROJECT_SOURCE_DIR}/libgwot/src)
add_test(NAME gwot_tests COMMAND gwot_tests)

# Where the yeast PPI benchmark data lives (tests that need it skip with a message when absent).
set(GWOT_PPI_DIR "${PROJECT_SOURCE_DIR}/../shared/data/ppi" CACHE PATH "Directory of the yeast PPI .mtx files")
target_compile_definitions(gwot_tests PRIVATE GWOT_PPI_DIR="${GWOT_PPI_DIR}")

# Python bindings (libgwot/python): the pytest suite tests/python, run by the interpreter the
# module was built for, with PYTHONPATH at the module's build directory. The module target is
# created after this directory is processed (top-level order), hence the deferred call.
function(gwot_add_python_bindings_test)
  if(TARGET gwot_python)
    get_target_property(_gwot_py_exe gwot_python GWOT_PYTHON_EXECUTABLE)
    get_target_property(_gwot_py_path gwot_python GWOT_PYTHONPATH)
    add_test(NAME python_bindings
      COMMAND ${_gwot_py_exe} -m pytest -q -p no:cacheprovider tests/python
      WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(python_bindings PROPERTIES
      ENVIRONMENT "PYTHONPATH=${_gwot_py_path};PYTHONDONTWRITEBYTECODE=1" TIMEOUT 300)
  endif()
endfunction()
cmake_language(DEFER DIRECTORY ${PROJECT_SOURCE_DIR} CALL gwot_add_python_bindings_test)

# Install into a temporary prefix and build every example against the installed package.
if(NOT GWOT_SANITIZE)
  add_test(NAME install_and_examples
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/install_examples.sh ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  set_tests_properties(install_and_examples PROPERTIES TIMEOUT 900)
endif()

# The application's tests (spd_app), when the application is built.
if(TARGET spd_cli)
  add_subdirectory(app)
endif()
