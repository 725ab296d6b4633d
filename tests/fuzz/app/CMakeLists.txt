# Fuzz targets of the app's input paths (configuration, checkpoints and their blobs, replay
# inputs, metrics CSV), each with its corpus in tests/fuzz/corpus/<target>/. With GWOT_FUZZ
# (clang; the fuzz-app preset) they are libFuzzer programs with a smoke run like the library's
# (tests/fuzz/smoke.sh) and scripts/fuzz.sh runs them long; in other builds (the ci preset) they
# are linked with corpus_replay.cpp and the suite replays every corpus input once.
# target:executions of its smoke run (fuzzing builds only).
set(SPD_FUZZ_TARGETS
  fuzz_app_config:20000
  fuzz_app_checkpoint:5000
  fuzz_app_replay:20000
  fuzz_app_csv:20000
)
foreach(entry IN LISTS SPD_FUZZ_TARGETS)
  string(REPLACE ":" ";" parts "${entry}")
  list(GET parts 0 t)
  list(GET parts 1 runs)
  set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/../corpus/${t})
  add_executable(${t} ${t}.cpp)
  target_link_libraries(${t} PRIVATE spd_cli gwot_build_flags)
  if(GWOT_FUZZ)
    target_link_options(${t} PRIVATE -fsanitize=fuzzer)
    add_test(NAME smoke_${t} COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/../smoke.sh $<TARGET_FILE:${t}> ${corpus} ${runs})
    set_tests_properties(smoke_${t} PROPERTIES TIMEOUT 120 LABELS fuzz)
  else()
    target_sources(${t} PRIVATE corpus_replay.cpp)
    add_test(NAME replay_${t} COMMAND ${t} ${corpus})
    set_tests_properties(replay_${t} PROPERTIES TIMEOUT 120 LABELS fuzz)
  endif()
endforeach()
