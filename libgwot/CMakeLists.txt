# libgwot: the library. Sources are listed explicitly so a new file is a deliberate change.
set(GWOT_SOURCES
  src/validate.cpp
  src/sinkhorn.cpp
  src/assignment.cpp
  src/assignment_jv.cpp
  src/assignment_sap.cpp
  src/assignment_hungarian.cpp
  src/emd.cpp
  src/network_simplex.cpp
  src/gromov_helpers.cpp
  src/gromov_cg.cpp
  src/gromov_entropic.cpp
  src/graph_io.cpp
  src/graph_generators.cpp
  src/graph_matching.cpp
  src/batched.cpp
  src/graph_set.cpp
)

add_library(gwot ${GWOT_SOURCES})
add_library(gwot::gwot ALIAS gwot)
target_include_directories(gwot PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(gwot PUBLIC cxx_std_20)
target_link_libraries(gwot
  PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX
  PRIVATE $<BUILD_INTERFACE:gwot_build_flags> SuiteSparse::cholmod)
set_target_properties(gwot PROPERTIES
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
  POSITION_INDEPENDENT_CODE ON)

# Installation: headers, library, and a CMake package so other projects can
#   find_package(gwot 0.1 CONFIG REQUIRED)  and  target_link_libraries(app PRIVATE gwot::gwot)
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set_target_properties(gwot PROPERTIES EXPORT_NAME gwot)
install(TARGETS gwot EXPORT gwotTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/gwot DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
set(GWOT_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/gwot)
install(EXPORT gwotTargets NAMESPACE gwot:: DESTINATION ${GWOT_CMAKE_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/gwotConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/gwotConfig.cmake INSTALL_DESTINATION ${GWOT_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/gwotConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/gwotConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/gwotConfigVersion.cmake
  ${PROJECT_SOURCE_DIR}/cmake/FindSuiteSparse.cmake
  DESTINATION ${GWOT_CMAKE_DIR})
