# render/: settings (no dependencies) and the SDL2 + OpenGL window.
add_library(curtain_render_defs INTERFACE)
target_include_directories(curtain_render_defs INTERFACE ${PROJECT_SOURCE_DIR})

# Reading PNG and JPEG images (stb_image and zlib, PRIVATE), without SDL or GL, so the
# config can check render.texture and render.backdrop where they were set, and the
# images' loader thread can be tested (and run under TSan) without a display.
add_library(curtain_render_image STATIC
  cloth_images.cpp     # the texture and backdrop, read again on the loader thread when they change
  image_check.cpp      # header, limits and structure, before stb_image sees a byte
  image_file.cpp       # image_header_problem, load_image
  image_loader.cpp     # the loader thread
)
target_include_directories(curtain_render_image PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(curtain_render_image
  PUBLIC curtain_render_defs Threads::Threads
  PRIVATE PkgConfig::STB ZLIB::ZLIB)
curtain_warnings(curtain_render_image)

if(CURTAIN_WITH_RENDER)
  # The window and the headless rasteriser. SDL2, Dear ImGui and stb stay PRIVATE: the
  # app sees only window.hpp. GL functions are loaded at run time through
  # SDL_GL_GetProcAddress (gl_api.hpp says why), so nothing links libGL/libOpenGL;
  # <GL/glcorearb.h> (libgl-dev) provides the types.
  add_library(curtain_render STATIC
    cloth_mesh.cpp       # ClothView → triangles with shade (shaded, textured)
    cloth_renderer.cpp   # GL: the VBO of live links or triangles, shaders, textures
    framing.cpp          # the letterbox, shared by GL, CPU and mouse
    gl_api.cpp           # GL entry points
    input_overlay_draw.cpp  # the raw-input overlay and the calibration screen (ImGui)
    link_segments.cpp    # ClothView → line segments (interpolated)
    overlays.cpp         # Dear ImGui: markers, HUD, tuning panel
    platform.cpp         # SDL: window, context, events, mouse, fullscreen
    png_file.cpp         # stb_image_write
    software_raster.cpp  # the CPU picture for --headless --screenshot
    style.cpp            # colours and marker looks
    window.cpp           # Window: the three parts sequenced per frame
  )
  target_link_libraries(curtain_render
    PUBLIC curtain_sim curtain_render_defs curtain_render_image
    # libimgui.a before SDL2: its prebuilt SDL backend needs SDL's symbols.
    PRIVATE PkgConfig::IMGUI SDL2::SDL2 PkgConfig::STB curtain_files)
  curtain_warnings(curtain_render)
endif()
