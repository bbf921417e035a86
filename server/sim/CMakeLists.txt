# The cloth core: standard library only. No clock, no sockets, no SDL, no threads.
# Public headers in include/curtain/sim/, sources in src/.
add_library(curtain_sim STATIC
  src/cloth.cpp
  src/cloth_view.cpp
  src/metrics.cpp
  src/pointer.cpp
  src/simulation.cpp
  src/step.cpp
)
target_include_directories(curtain_sim PUBLIC include)
target_compile_features(curtain_sim PUBLIC cxx_std_20)
curtain_warnings(curtain_sim)
curtain_sim_numerics(curtain_sim)
