# How each Debian package is found (tools/setup installs them; docs/installation.md lists them).
find_package(Threads REQUIRED)

# Google Highway (libhwy-dev): the sim's kernels use its headers only (server/sim detects
# the CPU itself), so nothing of it is linked and a binary needs no libhwy at run time.
# The headers are the same for every architecture: a cross build uses the host's.
if(CMAKE_CROSSCOMPILING)
  set(HWY_INCLUDE_DIR ${PROJECT_BINARY_DIR}/highway-include)
  if(NOT EXISTS /usr/include/hwy/highway.h)
    message(FATAL_ERROR "Highway's headers are missing: apt-get install libhwy-dev (tools/setup)")
  endif()
  file(MAKE_DIRECTORY ${HWY_INCLUDE_DIR})
  file(CREATE_LINK /usr/include/hwy ${HWY_INCLUDE_DIR}/hwy SYMBOLIC)
else()
  find_path(HWY_INCLUDE_DIR hwy/highway.h REQUIRED)
endif()
add_library(curtain::highway_headers INTERFACE IMPORTED)
set_target_properties(curtain::highway_headers PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${HWY_INCLUDE_DIR}")

# The sim alone (CURTAIN_SIM_ONLY, the aarch64 preset) needs nothing else but GoogleTest,
# built from the source Debian's googletest package ships (a cross build has no libgtest
# for its architecture).
if(CURTAIN_SIM_ONLY)
  if(NOT EXISTS /usr/src/googletest/CMakeLists.txt)
    message(FATAL_ERROR "GoogleTest's source is missing: apt-get install googletest (tools/setup)")
  endif()
  set(BUILD_GMOCK OFF CACHE BOOL "" FORCE)
  set(INSTALL_GTEST OFF CACHE BOOL "" FORCE)
  add_subdirectory(/usr/src/googletest ${PROJECT_BINARY_DIR}/googletest EXCLUDE_FROM_ALL SYSTEM)  # defines GTest::gtest_main
  target_compile_options(gtest PRIVATE -Wno-restrict)  # GCC 12 false positive in gtest.cc
  include(GoogleTest)
  return()
endif()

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
# libsystemd (libsystemd-dev): sd_notify, for readiness and the watchdog under systemd.
pkg_check_modules(SYSTEMD REQUIRED IMPORTED_TARGET libsystemd)

if(CURTAIN_WITH_RENDER)
  find_package(SDL2 REQUIRED CONFIG)
  find_package(X11 REQUIRED)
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
