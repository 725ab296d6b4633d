# Peer comparison driver: a small CLI that runs one gwot solver on problems written as raw
# binary files by run_peers.py and reports timings as one JSON line (see gwot_peer.cpp).
add_executable(gwot_peer gwot_peer.cpp)
target_link_libraries(gwot_peer PRIVATE gwot::gwot gwot_build_flags)

# SPD reward workload against the same batched algorithm in PyTorch (batched_torch.py).
add_executable(gwot_batched_peer gwot_batched_peer.cpp)
target_link_libraries(gwot_batched_peer PRIVATE gwot::gwot gwot_build_flags)

# spd_app's QMIX update against the same update in PyTorch (qmix_update_torch.py).
if(TARGET spd_marl)
  add_executable(qmix_update_peer qmix_update_peer.cpp)
  target_link_libraries(qmix_update_peer PRIVATE spd_marl gwot_build_flags)
endif()
