# Config: TOML file + --set overrides -> the Def structs of every module.
add_library(curtain_config STATIC
  src/load.cpp
  src/save.cpp
  src/schema.cpp
)
target_include_directories(curtain_config PUBLIC include)
target_link_libraries(curtain_config
  PUBLIC curtain_sim curtain_input_defs curtain_render_defs curtain_render_image
  PRIVATE tomlplusplus::tomlplusplus curtain_util curtain_render_warp)
curtain_warnings(curtain_config)
