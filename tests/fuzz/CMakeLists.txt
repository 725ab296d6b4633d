# libFuzzer targets (GWOT_FUZZ=ON, clang only): one per input path of the library, each with a
# seed corpus in tests/fuzz/corpus/<target>/ and a short smoke run in the test suite
# (tests/fuzz/smoke.sh). Long runs: docs/reliability.md. The library itself is compiled with
# -fsanitize=fuzzer-no-link in this build (cmake/GwotCompilerFlags.cmake), so the fuzzer sees
# its coverage; GWOT_SANITIZE adds ASan + UBSan (the asan preset).
set(GWOT_FUZZ_TARGETS
  fuzz_matrix_market
  fuzz_index_file
  fuzz_sinkhorn
  fuzz_emd
  fuzz_assignment
  fuzz_gromov
  fuzz_batched
)
set(GWOT_FUZZ_SMOKE_SECONDS 5 CACHE STRING "Seconds of fuzzing per target in the test suite's smoke runs")
foreach(t IN LISTS GWOT_FUZZ_TARGETS)
  add_executable(${t} ${t}.cpp)
  target_link_libraries(${t} PRIVATE gwot::gwot_static gwot_build_flags)
  target_link_options(${t} PRIVATE -fsanitize=fuzzer)
  add_test(NAME smoke_${t}
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/smoke.sh $<TARGET_FILE:${t}>
                   ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t} ${GWOT_FUZZ_SMOKE_SECONDS})
  set_tests_properties(smoke_${t} PROPERTIES TIMEOUT 120 LABELS fuzz)
endforeach()
