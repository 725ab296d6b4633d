# libFuzzer targets (GWOT_FUZZ=ON, clang only): one per input path of the library, each with a
# seed corpus in tests/fuzz/corpus/<target>/ and a short smoke run in the test suite
# (tests/fuzz/smoke.sh). Long runs: docs/reliability.md. The library itself is compiled with
# -fsanitize=fuzzer-no-link in this build (cmake/GwotCompilerFlags.cmake), so the fuzzer sees
# its coverage; GWOT_SANITIZE adds ASan + UBSan (the asan preset).
# target:executions of its smoke run (1 to 5 s each under ASan on the 2-core CI machine; a fixed
# count keeps the smoke runs deterministic: docs/reliability.md).
set(GWOT_FUZZ_TARGETS
  fuzz_matrix_market:40000
  fuzz_index_file:40000
  fuzz_sinkhorn:1500
  fuzz_emd:30000
  fuzz_assignment:15000
  fuzz_gromov:2500
  fuzz_batched:10000
  fuzz_unbalanced:40000
  fuzz_semirelaxed:30000
  fuzz_graph_matching:12000
)
foreach(entry IN LISTS GWOT_FUZZ_TARGETS)
  string(REPLACE ":" ";" parts "${entry}")
  list(GET parts 0 t)
  list(GET parts 1 runs)
  add_executable(${t} ${t}.cpp)
  target_link_libraries(${t} PRIVATE gwot::gwot_static gwot_build_flags)
  target_link_options(${t} PRIVATE -fsanitize=fuzzer)
  add_test(NAME smoke_${t}
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/smoke.sh $<TARGET_FILE:${t}>
                   ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t} ${runs})
  set_tests_properties(smoke_${t} PROPERTIES TIMEOUT 120 LABELS fuzz)
endforeach()
