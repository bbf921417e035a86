# Each command's setup around the runtime, and the executable. Their headers are private:
# nothing but main.cpp includes them. Each
# command adds its own subcommand and options (command_line.hpp).
add_library(curtain_commands STATIC
  bench_command.cpp
  calibrate_command.cpp
  command_line.cpp
  monitor_command.cpp
  replay_command.cpp
  run_command.cpp
  sweep_command.cpp
)
target_link_libraries(curtain_commands
  PUBLIC curtain_runtime curtain_sweep curtain_util
  PRIVATE curtain_input_net curtain_pcap curtain_monitor_printer CLI11::CLI11)
if(TARGET curtain_render)
  target_link_libraries(curtain_commands PRIVATE curtain_render)
  target_compile_definitions(curtain_commands PRIVATE CURTAIN_HAS_WINDOW=1)
endif()
curtain_warnings(curtain_commands)

add_executable(curtain main.cpp)
target_link_libraries(curtain PRIVATE curtain_commands CLI11::CLI11)
target_compile_definitions(curtain PRIVATE CURTAIN_VERSION_TEXT="curtain ${PROJECT_VERSION}")
curtain_warnings(curtain)
