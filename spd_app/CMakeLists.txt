# spd_app: the SPD pipeline. One static library per layer, linked in dependency order
#   common (headers) <- nn (Eigen), envs <- marl (nn, envs) <- url (marl, libgwot)
#   <- cli (everything + CLI11, toml++, json)
# Sources are globbed per layer folder so each layer owns its file list.
find_package(CLI11 2.1 CONFIG REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(TOMLPLUSPLUS REQUIRED IMPORTED_TARGET tomlplusplus)

function(spd_layer name)
  file(GLOB _src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.cpp)
  list(FILTER _src EXCLUDE REGEX ".*/main\\.cpp$")
  if(_src)
    add_library(spd_${name} STATIC ${_src})
    target_include_directories(spd_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
    target_compile_features(spd_${name} PUBLIC cxx_std_20)
    target_link_libraries(spd_${name} PUBLIC ${ARGN} PRIVATE gwot_build_flags)
    # Same Eigen allocator in every translation unit, whatever ISA it is built for (see libgwot).
    target_compile_definitions(spd_${name} PUBLIC EIGEN_MAX_ALIGN_BYTES=64)
    # Not envs: its files begin with the fp-contract pragma (envs/fp_contract_off.hpp,
    # docs/mpe.md), which must come before every definition, a precompiled header's included.
    if(NOT name STREQUAL "envs")
      gwot_precompile_headers(spd_${name} ${SPD_LAYER_PCH_${name}})
    endif()
  else()  # a layer with headers only (so far)
    add_library(spd_${name} INTERFACE)
    target_include_directories(spd_${name} INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(spd_${name} INTERFACE ${ARGN})
    target_compile_definitions(spd_${name} INTERFACE EIGEN_MAX_ALIGN_BYTES=64)
  endif()
endfunction()

# Headers a layer's files mostly include, precompiled once per layer (cmake/GwotCompileTime.cmake).
set(SPD_LAYER_PCH_nn <Eigen/Core>)
set(SPD_LAYER_PCH_marl <Eigen/Core>)
set(SPD_LAYER_PCH_url <Eigen/Core>)
set(SPD_LAYER_PCH_cli <Eigen/Core> <nlohmann/json.hpp>)
spd_layer(common)  # header-only conventions every layer shares (common/validity.hpp)
spd_layer(nn spd_common Eigen3::Eigen OpenMP::OpenMP_CXX)
spd_layer(envs spd_common nlohmann_json::nlohmann_json)
spd_layer(marl spd_nn spd_envs)
spd_layer(url spd_marl gwot::gwot_static)
spd_layer(cli spd_url PkgConfig::TOMLPLUSPLUS nlohmann_json::nlohmann_json CLI11::CLI11)

add_executable(spd_app cli/main.cpp)
target_link_libraries(spd_app PRIVATE spd_cli gwot_build_flags)

# MPI for `mpirun -n R spd_app pretrain` (url.schedule = rounds across ranks; docs/spd_app.md,
# "Skills in parallel"). AUTO uses Open MPI (libopenmpi-dev) when it is installed; the app builds
# and runs on one process without it.
set(GWOT_WITH_MPI AUTO CACHE STRING "spd_app with MPI: AUTO (when found), ON (required) or OFF")
set_property(CACHE GWOT_WITH_MPI PROPERTY STRINGS AUTO ON OFF)
if(NOT GWOT_WITH_MPI STREQUAL "OFF")
  if(GWOT_WITH_MPI STREQUAL "ON")
    find_package(MPI REQUIRED COMPONENTS CXX)
  else()
    find_package(MPI QUIET COMPONENTS CXX)
  endif()
endif()
if(MPI_CXX_FOUND)
  target_link_libraries(spd_cli PRIVATE MPI::MPI_CXX)
  target_compile_definitions(spd_cli PRIVATE SPD_WITH_MPI=1)
  message(STATUS "spd_app: with MPI (${MPI_CXX_LIBRARIES})")
else()
  message(STATUS "spd_app: without MPI (install libopenmpi-dev for mpirun runs)")
endif()
set(SPD_APP_WITH_MPI ${MPI_CXX_FOUND} PARENT_SCOPE)
