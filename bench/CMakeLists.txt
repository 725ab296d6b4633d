find_package(benchmark REQUIRED)

# The library's benchmarks, bench_<name>.cpp each, on Google Benchmark's main.
foreach(name sinkhorn assignment emd gromov graph_matching batched)
  add_executable(bench_${name} bench_${name}.cpp)
  target_link_libraries(bench_${name} PRIVATE gwot::gwot benchmark::benchmark_main gwot_build_flags)
endforeach()

add_subdirectory(peers)

# MPE environment steps/s against PettingZoo's numpy code (bench/peers/run_mpe_peer.sh); built
# beside the other peer drivers, and only with spd_app.
if(TARGET spd_envs)
  add_executable(mpe_steps_peer peers/mpe_steps_peer.cpp)
  target_link_libraries(mpe_steps_peer PRIVATE spd_envs gwot_build_flags)
  set_target_properties(mpe_steps_peer PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/peers)
  # Football environment steps/s (docs/football.md, "Throughput").
  add_executable(football_steps football_steps.cpp)
  target_link_libraries(football_steps PRIVATE spd_envs gwot_build_flags)
  # Goal rate of random and scripted play per map style (a difficulty probe).
  add_executable(football_policies football_policies.cpp)
  target_link_libraries(football_policies PRIVATE spd_envs gwot_build_flags)
endif()
# SPD rewards and d_sp under the reference's numerics: per-problem against batch-wide stopping
# on a trained run's episodes (docs/unsupervised-rewards.md, "GW numerics").
if(TARGET spd_cli)
  add_executable(spd_reward_stopping spd_reward_stopping.cpp)
  target_link_libraries(spd_reward_stopping PRIVATE spd_cli gwot_build_flags)
  # ... and in float against double (docs/unsupervised-rewards.md, "GW precision").
  add_executable(spd_reward_precision spd_reward_precision.cpp)
  target_link_libraries(spd_reward_precision PRIVATE spd_cli gwot_build_flags)
endif()
# One round's exchange under MPI, through spd_app's ProcessGroup (docs/benchmarks.md, "Skills in
# parallel"); with MPI only.
if(TARGET spd_cli AND SPD_APP_WITH_MPI)
  add_executable(rounds_allgather rounds_allgather.cpp)
  target_link_libraries(rounds_allgather PRIVATE spd_cli gwot_build_flags)
endif()
