# spd_app tests: one executable, one file per component (test_<layer>_<thing>.cpp).
file(GLOB SPD_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(spd_app_tests main.cpp ${SPD_TEST_SOURCES})
target_link_libraries(spd_app_tests PRIVATE spd_cli doctest::doctest gwot_build_flags)
gwot_unity_build(spd_app_tests 8)
gwot_precompile_headers(spd_app_tests <doctest/doctest.h> <Eigen/Core> <nlohmann/json.hpp>)
# main.cpp defines DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN before doctest.h: it cannot take the header precompiled without it.
set_source_files_properties(main.cpp PROPERTIES SKIP_PRECOMPILE_HEADERS ON SKIP_UNITY_BUILD_INCLUSION ON)
# Its two using-directives (envs and envs::football both have a Vec2) would reach the files after it.
set_source_files_properties(test_envs_football.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
target_compile_definitions(spd_app_tests PRIVATE
  SPD_APP_EXE="${CMAKE_BINARY_DIR}/spd_app/spd_app" SPD_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# mpirun for the MPI cases of test_cli_rounds.cpp, when spd_app is built with MPI.
if(SPD_APP_WITH_MPI AND MPIEXEC_EXECUTABLE)
  target_compile_definitions(spd_app_tests PRIVATE SPD_MPIRUN_EXE="${MPIEXEC_EXECUTABLE}")
endif()
add_dependencies(spd_app_tests spd_app)
add_test(NAME spd_app_tests COMMAND spd_app_tests)
set_tests_properties(spd_app_tests PROPERTIES TIMEOUT 900)
