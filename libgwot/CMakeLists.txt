# libgwot: the library. Sources are listed explicitly so a new file is a deliberate change.
set(GWOT_SOURCES
  src/validate.cpp
  src/sinkhorn.cpp
  src/assignment.cpp
  src/assignment_jv.cpp
  src/assignment_sap.cpp
  src/assignment_hungarian.cpp
)

add_library(gwot ${GWOT_SOURCES})
add_library(gwot::gwot ALIAS gwot)
target_include_directories(gwot PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(gwot PUBLIC cxx_std_20)
target_link_libraries(gwot
  PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX
  PRIVATE gwot_build_flags)
set_target_properties(gwot PROPERTIES
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
  POSITION_INDEPENDENT_CODE ON)
