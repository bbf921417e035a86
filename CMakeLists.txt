cmake_minimum_required(VERSION 3.25)
project(curtain VERSION 0.1.0 LANGUAGES CXX)

# Every dependency comes from a Debian package (tools/setup installs them).
# No FetchContent: the build machines have no internet.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

option(CURTAIN_WITH_RENDER "Build the SDL2 + OpenGL window (render/)" ON)
option(CURTAIN_SANITIZE "Build our targets with ASan and UBSan (the 'sanitize' preset, with CURTAIN_FUZZ)" OFF)
option(CURTAIN_TSAN "Build our targets with ThreadSanitizer (the 'tsan' preset)" OFF)
option(CURTAIN_BUILD_TESTS "Build the GoogleTest suites" ON)
option(CURTAIN_BUILD_BENCH "Build the Google Benchmark microbenchmarks" ON)
option(CURTAIN_SIM_ONLY "Build only the sim library and its tests (the 'aarch64' preset: a cross build run under qemu)" OFF)
option(CURTAIN_FUZZ "Build the libFuzzer targets with clang, ASan and UBSan (the 'sanitize' preset; tools/fuzz)" OFF)
# The sim's invariant checks (server/sim/include/curtain/sim/assert.hpp): on in Debug and
# the sanitizer builds, compiled out of every other build. Decided at the first configure.
# The tsan preset turns them off: its curtain runs the e2e tests, whose bounds on time a
# sim three times slower would strain; the sanitize stage runs the sim tests with them.
if(CMAKE_BUILD_TYPE STREQUAL "Debug" OR CURTAIN_SANITIZE OR CURTAIN_TSAN)
  set(curtain_sim_asserts_default ON)
else()
  set(curtain_sim_asserts_default OFF)
endif()
option(CURTAIN_SIM_ASSERTS "Compile the sim's invariant checks in (on for Debug and sanitize)" ${curtain_sim_asserts_default})

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(CurtainTargets)
include(CurtainDependencies)

# Test sources include their helpers from the repository root ("tests/support/process.hpp");
# the modules' own headers come from each module's public include folder.
add_library(curtain_test_root INTERFACE)
target_include_directories(curtain_test_root INTERFACE ${PROJECT_SOURCE_DIR})

if(CURTAIN_SIM_ONLY)
  add_subdirectory(server/sim)
  enable_testing()
  add_subdirectory(tests/sim)
  return()
endif()

add_subdirectory(server/sim)
add_subdirectory(server/util)
add_subdirectory(config)
add_subdirectory(input)
add_subdirectory(render)
add_subdirectory(server/app)
if(TARGET curtain)
  include(CurtainPackage)  # cmake --install, and the .deb (tools/package)
endif()

if(CURTAIN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
elseif(CURTAIN_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(CURTAIN_BUILD_BENCH)
  add_subdirectory(bench)
endif()
