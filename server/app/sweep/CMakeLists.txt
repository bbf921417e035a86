# curtain sweep: its scenes, the runs it measures, and its report (CSV, plot, front,
# recommendation). In process and clock-free but for the cost it measures.
add_library(curtain_sweep STATIC
  src/sweep_measure.cpp
  src/sweep_report.cpp
  src/sweep_scene.cpp
)
target_include_directories(curtain_sweep PUBLIC include)
target_link_libraries(curtain_sweep PUBLIC curtain_runtime curtain_sim curtain_config curtain_util)
curtain_warnings(curtain_sweep)
