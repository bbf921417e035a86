# Each command's setup around the runtime, and the executable. Their headers are private to
# this folder: command_line.cpp, the one file that includes CLI11, puts every command's
# options on the command line (command_line.hpp).
add_library(curtain_commands STATIC
  bench_command.cpp
  calibrate_command.cpp
  command_line.cpp
  monitor_command.cpp
  replay_command.cpp
  run_command.cpp
  service_notify.cpp
  sweep_command.cpp
)
target_link_libraries(curtain_commands
  PUBLIC curtain_runtime curtain_sweep curtain_util
  PRIVATE curtain_input_net curtain_pcap curtain_monitor_printer CLI11::CLI11 PkgConfig::SYSTEMD)
if(TARGET curtain_render)
  target_link_libraries(curtain_commands PRIVATE curtain_render)
  target_compile_definitions(curtain_commands PRIVATE CURTAIN_HAS_WINDOW=1)
endif()
curtain_warnings(curtain_commands)

# For tests of what a command does that no output of the program shows (bench_hands.hpp).
add_library(curtain_commands_internals INTERFACE)
target_include_directories(curtain_commands_internals INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})

add_executable(curtain main.cpp)
target_link_libraries(curtain PRIVATE curtain_commands)
target_compile_definitions(curtain PRIVATE CURTAIN_VERSION_TEXT="curtain ${PROJECT_VERSION}")
curtain_warnings(curtain)
