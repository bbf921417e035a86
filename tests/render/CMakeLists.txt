# Reading images: the checks before stb_image, the files, and the loader thread. No
# display, so they build and run without the window too (and under TSan: label threads).
add_executable(curtain_render_image_tests
  cloth_images_test.cpp   # ClothImages: start, the loader thread, problems told once
  image_check_test.cpp    # valid images of each kind, and the truncated, corrupt and bomb ones
)
target_link_libraries(curtain_render_image_tests PRIVATE curtain_test_root curtain_render_internals
  curtain_render_image curtain_test_images curtain_test_support curtain_test_stb_peak GTest::gtest_main)
curtain_warnings(curtain_render_image_tests)
# stb_image's allocations counted, in a copy of its own (stb_peak.hpp). Compiled as libstb
# is, at the build type's flags and with no sanitizer (like a library the sanitizers do not
# instrument), so its 2 M-pixel decodes take a tenth of a second under TSan too.
add_library(curtain_test_stb_peak OBJECT stb_peak.cpp)
target_link_libraries(curtain_test_stb_peak PRIVATE curtain_test_root PkgConfig::STB)
gtest_discover_tests(curtain_render_image_tests TEST_PREFIX "render." DISCOVERY_TIMEOUT 60
  PROPERTIES LABELS threads TIMEOUT 60)

# The warp's geometry (corner pin, grid, mesh, blend, checks): no display.
add_executable(curtain_render_warp_tests warp_test.cpp)
target_link_libraries(curtain_render_warp_tests PRIVATE curtain_render_warp GTest::gtest_main)
curtain_warnings(curtain_render_warp_tests)
gtest_discover_tests(curtain_render_warp_tests TEST_PREFIX "render." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 60)

# The window's tests. They need a display: ctest runs each one under its own Xvfb
# (xvfb-run -a picks a free display number, so parallel runs do not clash), where Mesa's
# llvmpipe renders deterministically. One more entry repeats the GL tests through SDL's
# offscreen driver (EGL, no X server at all).
if(NOT TARGET curtain_render)
  return()
endif()

# What the GL tests and the render benchmarks share: scenes, golden paths, PNG reading.
add_library(curtain_render_test_support STATIC render_test_support.cpp)
target_link_libraries(curtain_render_test_support PUBLIC curtain_test_root curtain_render_internals
  curtain_render curtain_sim SDL2::SDL2 PRIVATE GTest::gtest PkgConfig::STB)
target_compile_definitions(curtain_render_test_support PRIVATE
  CURTAIN_RENDER_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/golden"
  CURTAIN_RENDER_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/output")
curtain_warnings(curtain_render_test_support)

# A libGL stand-in whose contexts report OpenGL 3.2 (gl_3_2_driver.cpp), for NoDisplay's
# test that the window refuses a context under 3.3. libGLX stays its dependency although no
# symbol is linked from it (--no-as-needed): that is where SDL's dlsym finds the rest of GLX.
find_package(OpenGL REQUIRED COMPONENTS OpenGL GLX)
add_library(curtain_test_gl_3_2_driver MODULE gl_3_2_driver.cpp)
target_link_libraries(curtain_test_gl_3_2_driver PRIVATE "-Wl,--no-as-needed" OpenGL::GLX ${CMAKE_DL_LIBS})
curtain_warnings(curtain_test_gl_3_2_driver)

add_executable(curtain_render_tests
  fullscreen_test.cpp     # fullscreen fills the display, render.display checked, hidden = no drawing
  gl_program_test.cpp     # the GL entry points loaded or named missing; shaders refused by stage
  golden_test.cpp         # the GL picture vs a committed PNG, and its statistics
  headless_test.cpp       # write_headless_png, alone and against the GL picture
  input_test.cpp          # synthetic SDL mouse and keys through a window
  no_display_test.cpp     # refusing cleanly
  overlay_test.cpp        # HUD, panel, markers, colors; outputs: blend, test pattern, rewarp
  panel_test.cpp          # slider clicks → set_value; the panel keeps its clicks
  style_test.cpp          # render.style: mesh, CPU and GL pictures, tears, folds, bad images
  unit_test.cpp           # framing, styles, keys, mouse, segments, outputs' mouse, overlay and backdrop, PNG: no display
)
# ImGui (before SDL2, as for curtain_render): unit_test.cpp reads the overlay's draw lists.
target_link_libraries(curtain_render_tests PRIVATE curtain_render_test_support curtain_config PkgConfig::IMGUI
  SDL2::SDL2 PkgConfig::STB GTest::gtest_main)
target_compile_definitions(curtain_render_tests PRIVATE
  CURTAIN_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config"
  CURTAIN_RENDER_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/golden"
  CURTAIN_RENDER_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/output"
  CURTAIN_TEST_GL_3_2_DRIVER="$<TARGET_FILE:curtain_test_gl_3_2_driver>")
add_dependencies(curtain_render_tests curtain_test_gl_3_2_driver)
curtain_warnings(curtain_render_tests)

find_program(CURTAIN_XVFB_RUN xvfb-run)
if(CURTAIN_XVFB_RUN)
  # gtest_discover_tests runs the executable through CROSSCOMPILING_EMULATOR both to list
  # the tests and to run each of them, so discovery gets a display too.
  # -noreset: by default an X server resets when its last client leaves, and under load
  # (parallel ctest) the reset takes long enough that a test opening its second window
  # is refused ("cannot open X display"). Without the reset that never happens.
  set_target_properties(curtain_render_tests PROPERTIES
    CROSSCOMPILING_EMULATOR "${CURTAIN_XVFB_RUN};-a;-s;-screen 0 1280x720x24 -noreset")
  gtest_discover_tests(curtain_render_tests TEST_PREFIX "render." DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT_MODIFICATION "SDL_VIDEODRIVER=unset:" TIMEOUT 120)
else()
  message(STATUS "xvfb-run not found: the render tests use SDL's offscreen driver only")
  gtest_discover_tests(curtain_render_tests TEST_PREFIX "render." DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "SDL_VIDEODRIVER=offscreen" TIMEOUT 120)
endif()

# The GL tests again, through EGL with no X server (same golden image). The executable is
# named by path, not as a target, so CMake does not put the Xvfb emulator in front of it.
# Not Panel.*: ImGui's SDL backend takes the pointer from a real, focused window, which
# the offscreen driver does not have.
add_test(NAME render.offscreen_egl
  COMMAND $<TARGET_FILE:curtain_render_tests> --gtest_filter=GoldenImage.*:WindowInput.*:Overlays.*:HeadlessPng.*)
set_tests_properties(render.offscreen_egl PROPERTIES TIMEOUT 180
  ENVIRONMENT_MODIFICATION "DISPLAY=unset:;WAYLAND_DISPLAY=unset:;SDL_VIDEODRIVER=set:offscreen")

# Frame times (never asserted): see the comment at the top of render_bench.cpp.
if(CURTAIN_BUILD_BENCH AND TARGET benchmark::benchmark)
  add_executable(curtain_render_bench render_bench.cpp)
  target_link_libraries(curtain_render_bench PRIVATE curtain_render_test_support
    SDL2::SDL2 PkgConfig::STB GTest::gtest benchmark::benchmark)
  target_compile_definitions(curtain_render_bench PRIVATE
    CURTAIN_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config"
    CURTAIN_RENDER_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/golden"
    CURTAIN_RENDER_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/output")
  curtain_warnings(curtain_render_bench)
  # What the outputs' warp and blend cost (bench/warp.sh).
  add_executable(curtain_warp_bench warp_bench.cpp)
  target_link_libraries(curtain_warp_bench PRIVATE curtain_render_test_support
    SDL2::SDL2 PkgConfig::STB GTest::gtest benchmark::benchmark)
  target_compile_definitions(curtain_warp_bench PRIVATE
    CURTAIN_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config"
    CURTAIN_RENDER_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/golden"
    CURTAIN_RENDER_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/output")
  curtain_warnings(curtain_warp_bench)
endif()
