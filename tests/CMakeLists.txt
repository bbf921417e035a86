# Tests mirror the modules; every suite goes through ctest via gtest_discover_tests. Every
# test has a TIMEOUT (PROPERTIES TIMEOUT at each discovery), sized at about ten times its
# suite's slowest case, so a regression that hangs fails in minutes instead of stalling CI.
#
# Label `threads`: the tests with more than one thread; the tsan preset runs them under TSan.
#
# A test with two labels gets them from curtain_test_labels, after discovery: CMake 3.25's
# gtest_discover_tests cannot pass a list through PROPERTIES (LABELS "e2e;threads" arrives
# as two arguments, and `threads` swallows the next property). ctest includes the file
# written here after the target's discovered tests, whose names are in ${target}_TESTS.
function(curtain_test_labels target)
  set(file "${CMAKE_CURRENT_BINARY_DIR}/${target}_labels.cmake")
  file(WRITE "${file}" "if(DEFINED ${target}_TESTS)\n"
                       "  set_tests_properties(\${${target}_TESTS} PROPERTIES LABELS \"${ARGN}\")\n"
                       "endif()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${file}")
endfunction()

add_subdirectory(support)
add_subdirectory(sim)
add_subdirectory(files)
add_subdirectory(config)
add_subdirectory(app)
add_subdirectory(e2e)
add_subdirectory(mutate)
foreach(module input pcap render gallery fuzz)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()

# How the test code here is compiled: every test program (an executable that links
# GoogleTest) and every helper library. What a figure in docs/performance.md is measured
# with keeps its build type's flags: a benchmark (what links Google Benchmark) and a target
# marked CURTAIN_TIMED; so does a fuzzer's main.
# - At -O1. Test code is the checking around calls into the product's libraries, which keep
#   their build type's flags (-O3 in Release); -O1 compiles it in a little over half the
#   time of -O3 (tests/pcap/pcap_test.cpp: 7.9 s against 14.1 s). Floating point is the
#   same at every level: there is no -ffast-math, and no FMA to contract into (x86-64's
#   baseline has none, and the sim's numerics rule turns contraction off where it does).
# - GoogleTest's header parsed once per program of three sources or more (a precompiled
#   header; about a second saved per source, and for one or two sources the header's own
#   compile costs as much).
function(curtain_test_programs dir)
  get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
  foreach(target IN LISTS targets)
    get_target_property(type ${target} TYPE)
    get_target_property(libraries ${target} LINK_LIBRARIES)
    get_target_property(timed ${target} CURTAIN_TIMED)
    set(program OFF)
    if(type STREQUAL "EXECUTABLE" AND libraries MATCHES "GTest::")
      set(program ON)
    endif()
    if(timed OR libraries MATCHES "benchmark::" OR NOT (program OR type MATCHES "^(STATIC|OBJECT)_LIBRARY$"))
      continue()
    endif()
    target_compile_options(${target} PRIVATE -O1)
    if(NOT program)
      continue()
    endif()
    get_target_property(sources ${target} SOURCES)
    list(FILTER sources INCLUDE REGEX "\\.cpp$")
    list(LENGTH sources source_count)
    if(source_count GREATER_EQUAL 3)
      target_precompile_headers(${target} PRIVATE <gtest/gtest.h>)
    endif()
  endforeach()
  get_property(subdirectories DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
  foreach(subdirectory IN LISTS subdirectories)
    curtain_test_programs(${subdirectory})
  endforeach()
endfunction()
curtain_test_programs(${CMAKE_CURRENT_SOURCE_DIR})

# The repository explains itself: no file but CHANGELOG.md cites a tracker's issue number,
# none refers to a folder beside the repository, and every relative Markdown link and
# every repository path the README and docs/ name is a tracked file. Needs python3 and git
# (a clean clone, as CI has); prints each offence as FILE:LINE.
add_test(NAME repo.References
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/repo/check_references.py ${PROJECT_SOURCE_DIR})
# The check itself, on a small repository it makes: it reports exactly what was planted.
add_test(NAME repo.ReferencesCheckFindsWhatIsPlanted
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/repo/check_references_test.py)
# Every C++ file as .clang-format says.
add_test(NAME repo.Format COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/repo/check_format.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(repo.References repo.ReferencesCheckFindsWhatIsPlanted repo.Format PROPERTIES LABELS repo TIMEOUT 60)
