# What the commands share: the runtime (clock, substeps, frontend), the hand-off from the
# network thread, the sim controller, the window and headless frontends, recording,
# replay, the state file, latency, the thread pool, the files a command writes.
add_library(curtain_runtime STATIC
  src/frame_times.cpp
  src/frontend.cpp
  src/input_handoff.cpp
  src/output_files.cpp
  src/packet_source.cpp
  src/recording.cpp
  src/replay_session.cpp
  src/runtime.cpp
  src/sim_controller.cpp
  src/source_inspector.cpp
  src/startup.cpp
  src/state_file.cpp
  src/thread_pool.cpp
)
target_include_directories(curtain_runtime PUBLIC include)
target_link_libraries(curtain_runtime
  PUBLIC curtain_sim curtain_util curtain_config curtain_input curtain_input_defs curtain_input_net curtain_pcap
         curtain_render_defs curtain_render_image Threads::Threads)
if(TARGET curtain_render)
  target_link_libraries(curtain_runtime PRIVATE curtain_render)
  target_compile_definitions(curtain_runtime PRIVATE CURTAIN_HAS_WINDOW=1)
endif()
curtain_warnings(curtain_runtime)
