# How every example builds: main.cpp linked against gwot::gwot, which is the in-tree target when
# examples/CMakeLists.txt adds the example to the library's build, and otherwise comes from the
# installed package (the example configured on its own, as tests/install_examples.sh does).
macro(gwot_example name)
  if(NOT TARGET gwot::gwot)
    find_package(gwot 0.1 CONFIG REQUIRED)
  endif()
  add_executable(${name} main.cpp)
  target_link_libraries(${name} PRIVATE gwot::gwot)
endmacro()
