# How each Debian package is found (tools/setup installs them; docs/installation.md lists them).
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)

# oscpack: Debian ships headers and liboscpack.so, but no CMake config or .pc file.
find_path(OSCPACK_INCLUDE_DIR oscpack/osc/OscReceivedElements.h REQUIRED)
find_library(OSCPACK_LIBRARY NAMES oscpack REQUIRED)
add_library(oscpack::oscpack UNKNOWN IMPORTED)
set_target_properties(oscpack::oscpack PROPERTIES
  IMPORTED_LOCATION "${OSCPACK_LIBRARY}"
  INTERFACE_INCLUDE_DIRECTORIES "${OSCPACK_INCLUDE_DIR}")

# Asio: header-only, no CMake config.
find_path(ASIO_INCLUDE_DIR asio.hpp REQUIRED)
add_library(asio::asio INTERFACE IMPORTED)
set_target_properties(asio::asio PROPERTIES
  INTERFACE_INCLUDE_DIRECTORIES "${ASIO_INCLUDE_DIR}"
  INTERFACE_COMPILE_DEFINITIONS "ASIO_STANDALONE;ASIO_NO_DEPRECATED"
  INTERFACE_LINK_LIBRARIES Threads::Threads)

find_package(tomlplusplus 3 REQUIRED)
find_package(CLI11 2 REQUIRED)
pkg_check_modules(PCAP REQUIRED IMPORTED_TARGET libpcap)

if(CURTAIN_WITH_RENDER)
  find_package(SDL2 REQUIRED CONFIG)
  set(OpenGL_GL_PREFERENCE GLVND)
  find_package(OpenGL REQUIRED COMPONENTS OpenGL)
  pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
endif()
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
# zlib: the image checks inflate a PNG's data to see what it holds before stb_image does.
find_package(ZLIB REQUIRED)

if(CURTAIN_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()
if(CURTAIN_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()
