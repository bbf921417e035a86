# render/: settings (no dependencies) and the SDL2 + OpenGL window.
add_library(curtain_render_defs INTERFACE)
target_include_directories(curtain_render_defs INTERFACE ${PROJECT_SOURCE_DIR})
