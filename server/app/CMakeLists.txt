# server/app: the only module with threads, the wall clock, signals and the wiring.
add_library(curtain_app STATIC
  bench_command.cpp
  logger.cpp
  run_command.cpp
  signals.cpp
  state_file.cpp
  thread_pool.cpp
)
target_include_directories(curtain_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(curtain_app
  PUBLIC curtain_sim curtain_config curtain_input_defs Threads::Threads)
curtain_warnings(curtain_app)

add_executable(curtain main.cpp)
target_link_libraries(curtain PRIVATE curtain_app CLI11::CLI11)
curtain_warnings(curtain)
