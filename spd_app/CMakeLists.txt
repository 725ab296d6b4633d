# spd_app: the SPD pipeline. One static library per layer, linked in dependency order
#   nn (Eigen) <- marl (nn, envs) <- url (marl, libgwot) <- cli (everything + CLI11, toml++, json)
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
  else()  # a layer with headers only (so far)
    add_library(spd_${name} INTERFACE)
    target_include_directories(spd_${name} INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(spd_${name} INTERFACE ${ARGN})
    target_compile_definitions(spd_${name} INTERFACE EIGEN_MAX_ALIGN_BYTES=64)
  endif()
endfunction()

spd_layer(nn Eigen3::Eigen OpenMP::OpenMP_CXX)
spd_layer(envs nlohmann_json::nlohmann_json)
spd_layer(marl spd_nn spd_envs)
spd_layer(url spd_marl gwot::gwot_static)
spd_layer(cli spd_url PkgConfig::TOMLPLUSPLUS nlohmann_json::nlohmann_json CLI11::CLI11)

add_executable(spd_app cli/main.cpp)
target_link_libraries(spd_app PRIVATE spd_cli gwot_build_flags)
