# Helpers for the tests: a JSON reader, process control with timeouts, and the one way the
# e2e tests start and end a headless curtain run.
add_library(curtain_test_support STATIC headless_run.cpp json.cpp process.cpp)
target_link_libraries(curtain_test_support PUBLIC curtain_test_root PRIVATE GTest::gtest)
target_compile_definitions(curtain_test_support PUBLIC CURTAIN_BIN="$<TARGET_FILE:curtain>"
                           CURTAIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}" CURTAIN_VERSION="${PROJECT_VERSION}")
curtain_warnings(curtain_test_support)

# Image files made byte by byte (zlib for PNGs, stb_image_write for a photographic JPEG).
add_library(curtain_test_images STATIC image_files.cpp)
target_link_libraries(curtain_test_images PUBLIC curtain_test_root PRIVATE ZLIB::ZLIB PkgConfig::STB)
curtain_warnings(curtain_test_images)

# Emulated bridges: one frame's datagrams as each bridge's own source builds them.
add_library(curtain_test_bridges STATIC bridge_emulators.cpp)
target_link_libraries(curtain_test_bridges PUBLIC curtain_test_root PRIVATE oscpack::oscpack)
curtain_warnings(curtain_test_bridges)

# A display of a test's own (Xvfb, openbox), xdotool driving it at a person's pace, and
# screenshots read back (stb_image).
add_library(curtain_test_window STATIC x_display.cpp)
target_link_libraries(curtain_test_window PUBLIC curtain_test_support PRIVATE PkgConfig::STB)
curtain_warnings(curtain_test_window)
