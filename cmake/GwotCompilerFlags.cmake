# Warning, architecture and sanitizer flags shared by every target of the project.
# They are attached to an INTERFACE target (gwot_build_flags) that is linked PRIVATE,
# so none of them leak into the installed package's usage requirements.
add_library(gwot_build_flags INTERFACE)
target_compile_options(gwot_build_flags INTERFACE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor>)
# Clang reports an OpenMP simd loop it could not vectorise as a warning (-Wpass-failed): a
# missed optimisation hint, not a defect, so it must not fail -Werror builds.
target_compile_options(gwot_build_flags INTERFACE $<$<CXX_COMPILER_ID:Clang>:-Wno-pass-failed>)
if(GWOT_WERROR)
  target_compile_options(gwot_build_flags INTERFACE $<$<CXX_COMPILER_ID:GNU,Clang>:-Werror>)
endif()
if(GWOT_NATIVE)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag(-march=native GWOT_HAS_MARCH_NATIVE)
  if(GWOT_HAS_MARCH_NATIVE)
    target_compile_options(gwot_build_flags INTERFACE -march=native)
    # GCC 12's own AVX-512 intrinsic headers trip -Wuninitialized through _mm512_undefined_*
    # (GCC bug 105593, fixed in GCC 13); Eigen uses them, so -Werror builds would fail.
    if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
      target_compile_options(gwot_build_flags INTERFACE -Wno-uninitialized -Wno-maybe-uninitialized)
    endif()
  endif()
endif()
if(GWOT_SANITIZE)
  target_compile_options(gwot_build_flags INTERFACE
    -fsanitize=${GWOT_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  target_link_options(gwot_build_flags INTERFACE -fsanitize=${GWOT_SANITIZE})
endif()
if(GWOT_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "GWOT_FUZZ=ON needs clang (libFuzzer), but the C++ compiler is "
                        "${CMAKE_CXX_COMPILER_ID}: configure with CXX=clang++-14 (Debian: clang-14, "
                        "libclang-rt-14-dev, libomp-14-dev), e.g. the asan preset")
  endif()
  # Coverage instrumentation for the fuzzer in every object; only the fuzz targets link its main.
  target_compile_options(gwot_build_flags INTERFACE -fsanitize=fuzzer-no-link
    "-fsanitize-coverage-ignorelist=${CMAKE_CURRENT_LIST_DIR}/fuzz-coverage-ignorelist.txt")
endif()
