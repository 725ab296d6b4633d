# Build-time measures: what is compiled stays the same, only how many times the compiler reads it.
# The test suite's two builds (ci and asan presets) have to fit a 2-core CI machine, and most of
# their time is the compiler front end re-reading Eigen, doctest and pybind11 in every file.
#
# gwot_unity_build(target batch): the target's sources compiled `batch` files at a time (CMake's
# UNITY_BUILD). Used only for the test executables and the Python module, whose files are
# glue around the library: the library and spd_app keep one object per file, so that no
# inlining across files can change a single bit of what they compute. GWOT_UNITY_TESTS=OFF
# compiles those targets file by file again (e.g. for clang-tidy, or to find a name clash).
option(GWOT_UNITY_TESTS "Unity builds for the test executables and the Python module (faster builds)" ON)
function(gwot_unity_build target batch)
  if(GWOT_UNITY_TESTS)
    set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE ${batch})
  endif()
endfunction()

# gwot_precompile_headers(target header...): the headers most of a target's files include,
# parsed once per target instead of once per file (CMake's precompiled headers). The headers
# mean the same either way, but GCC may lay the code out differently (stack slots, clones,
# instruction order), as after any edit; scripts/same-runs.sh found the app's runs identical
# with and without. Two prices: a file that forgets an include of its own still compiles
# (GWOT_PRECOMPILE_HEADERS=OFF, as in the package preset, catches that), and a file that must
# begin with a pragma cannot take one (spd_app's envs layer).
option(GWOT_PRECOMPILE_HEADERS "Precompiled headers for the library, spd_app and their tests (faster builds)" ON)
set(GWOT_PCH_STANDARD <algorithm> <cmath> <cstdint> <filesystem> <functional> <limits> <memory>
    <optional> <random> <span> <sstream> <stdexcept> <string> <utility> <vector>)
function(gwot_precompile_headers target)
  if(GWOT_PRECOMPILE_HEADERS)
    target_precompile_headers(${target} PRIVATE ${GWOT_PCH_STANDARD} ${ARGN})
  endif()
endfunction()
