# render/: settings (no dependencies) and the SDL2 + OpenGL window. Public headers in
# include/curtain/render/; the sources and the headers only they use (SDL, GL and ImGui
# among them) in src/, on no other target's include path.
add_library(curtain_render_defs INTERFACE)
target_include_directories(curtain_render_defs INTERFACE include)
target_link_libraries(curtain_render_defs INTERFACE curtain_sim)

# Reading PNG and JPEG images (stb_image and zlib, PRIVATE), without SDL or GL, so the
# config can check render.texture and render.backdrop where they were set, and the
# images' loader thread can be tested (and run under TSan) without a display.
add_library(curtain_render_image STATIC
  src/cloth_images.cpp     # the texture and backdrop, read again on the loader thread when they change
  src/image_check.cpp      # header, limits and structure, before stb_image sees a byte
  src/image_file.cpp       # image_header_problem, load_image
  src/image_loader.cpp     # the loader thread
)
target_include_directories(curtain_render_image PUBLIC include)
target_link_libraries(curtain_render_image
  PUBLIC curtain_render_defs Threads::Threads
  PRIVATE PkgConfig::STB ZLIB::ZLIB)
curtain_warnings(curtain_render_image)

# An output's warp and blend as geometry (no SDL or GL): the config checks warps with it,
# the window and the CPU rasteriser draw with it.
add_library(curtain_render_warp STATIC
  src/warp.cpp             # corner pin, bilinear grid, mesh, edge blend, checks
)
target_include_directories(curtain_render_warp PUBLIC include)
target_link_libraries(curtain_render_warp PUBLIC curtain_render_defs)
curtain_warnings(curtain_render_warp)

if(CURTAIN_WITH_RENDER)
  # The window and the headless rasteriser. SDL2, Dear ImGui and stb stay PRIVATE: the
  # app sees only window.hpp. GL functions are loaded at run time through
  # SDL_GL_GetProcAddress (gl_api.hpp says why), so nothing links libGL/libOpenGL;
  # <GL/glcorearb.h> (libgl-dev) provides the types.
  add_library(curtain_render STATIC
    src/cloth_mesh.cpp       # ClothView → triangles with shade (shaded, textured)
    src/gl_program.cpp       # GL: a program from two shaders
    src/cloth_renderer.cpp   # GL: the VBO of live links or triangles, shaders, textures
    src/framing.cpp          # the letterbox, shared by GL, CPU and mouse
    src/gl_api.cpp           # GL entry points
    src/input_overlay_draw.cpp  # the raw-input overlay and the calibration screen (ImGui)
    src/key_trickle.cpp      # at most one press and one release of a key a frame, for ImGui 1.86
    src/link_segments.cpp    # ClothView → line segments (interpolated)
    src/output_raster.cpp    # the outputs' warped, blended pictures on the CPU
    src/output_renderer.cpp  # GL: each output's off-screen picture through its warp mesh and blend
    src/outputs.cpp          # the outputs on the displays, the mouse through the warp, warp mode
    src/overlays.cpp         # Dear ImGui: markers, HUD, tuning panel
    src/platform.cpp         # SDL: window, context, events, mouse, fullscreen
    src/png_file.cpp         # stb_image_write
    src/software_raster.cpp  # the CPU picture for --headless --screenshot
    src/style.cpp            # colors and marker looks
    src/window.cpp           # Window: the three parts sequenced per frame
  )
  target_link_libraries(curtain_render
    PUBLIC curtain_sim curtain_render_defs curtain_render_image curtain_render_warp
    # libimgui.a before SDL2: its prebuilt SDL backend needs SDL's symbols.
    # Xlib (libx11-dev, as SDL's x11 driver uses it): the window survives the X server's
    # death (platform.cpp, Platform::display_lost).
    PRIVATE PkgConfig::IMGUI SDL2::SDL2 PkgConfig::STB curtain_util X11::X11)
  curtain_warnings(curtain_render)
endif()

# render's own tests reach its internals (the letterbox, the mesh, the rasteriser, styles)
# through this target, so the build says which tests may.
add_library(curtain_render_internals INTERFACE)
target_include_directories(curtain_render_internals INTERFACE src)
