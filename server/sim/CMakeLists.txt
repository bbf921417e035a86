# The cloth core: standard library only. No clock, no sockets, no SDL, no threads.
add_library(curtain_sim STATIC
  cloth.cpp
  cloth_view.cpp
  metrics.cpp
  pointer.cpp
  simulation.cpp
  step.cpp
)
target_include_directories(curtain_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_features(curtain_sim PUBLIC cxx_std_20)
curtain_warnings(curtain_sim)
curtain_sim_numerics(curtain_sim)
