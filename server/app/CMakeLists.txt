# server/app: the only module with threads, the wall clock, signals and the wiring.

# The lines `curtain monitor` prints, without its sockets or threads: the `monitor` fuzz
# target drives it through the decode entry too.
add_library(curtain_monitor_printer STATIC monitor_printer.cpp)
target_include_directories(curtain_monitor_printer PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(curtain_monitor_printer PUBLIC curtain_config curtain_input)
curtain_warnings(curtain_monitor_printer)

add_library(curtain_app STATIC
  bench_command.cpp
  calibrate_command.cpp
  command_setup.cpp
  frontend.cpp
  input_hub.cpp
  line_writer.cpp
  logger.cpp
  monitor_command.cpp
  output_files.cpp
  recording.cpp
  replay_command.cpp
  replay_session.cpp
  run_command.cpp
  runtime.cpp
  signals.cpp
  source_inspector.cpp
  sim_driver.cpp
  state_file.cpp
  sweep_command.cpp
  sweep_measure.cpp
  sweep_report.cpp
  sweep_scene.cpp
  text.cpp
  thread_pool.cpp
)
target_include_directories(curtain_app PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(curtain_app
  PUBLIC curtain_sim curtain_config curtain_input curtain_input_defs Threads::Threads
  PRIVATE curtain_input_net curtain_pcap curtain_monitor_printer curtain_files)
if(TARGET curtain_render)
  target_link_libraries(curtain_app PRIVATE curtain_render)
  target_compile_definitions(curtain_app PRIVATE CURTAIN_HAS_WINDOW=1)
endif()
curtain_warnings(curtain_app)

add_executable(curtain main.cpp)
target_link_libraries(curtain PRIVATE curtain_app CLI11::CLI11)
target_compile_definitions(curtain PRIVATE CURTAIN_VERSION_TEXT="curtain ${PROJECT_VERSION}")
curtain_warnings(curtain)
