# Fuzzing (libFuzzer from Debian's clang-14; docs/testing.md, Fuzzing). The `fuzz` preset builds
# the five targets under ASan + UBSan, and `tools/fuzz` runs them: decode, pcap, config
# (the loader, and the saver writing into the same text), monitor (every line `curtain
# monitor` prints for a datagram is one line of strict JSON with its kind's documented
# fields) and image (the checks and decode of an image file). The ordinary build has a
# ctest that feeds every saved corpus and regression input through the same checks, so a
# reintroduced bug fails without a fuzzer too.

# The checks of each target, the scan-versus-oscpack comparison and the strict JSON reader
# they use.
add_library(curtain_fuzz_targets STATIC targets.cpp osc_agreement.cpp strict_json.cpp)
target_include_directories(curtain_fuzz_targets PUBLIC ${PROJECT_SOURCE_DIR})  # tests/fuzz/*.hpp
target_link_libraries(curtain_fuzz_targets
  PUBLIC curtain_input
  PRIVATE curtain_pcap curtain_config curtain_monitor_printer curtain_render_image oscpack::oscpack
          tomlplusplus::tomlplusplus)
curtain_warnings(curtain_fuzz_targets)

if(CURTAIN_FUZZ)
  foreach(target decode:check_decode pcap:check_capture config:check_config monitor:check_monitor image:check_image)
    string(REPLACE ":" ";" parts ${target})
    list(GET parts 0 name)
    list(GET parts 1 check)
    add_executable(curtain_fuzz_${name} fuzz_main.cpp)
    target_compile_definitions(curtain_fuzz_${name} PRIVATE CURTAIN_FUZZ_CHECK=${check})
    target_link_libraries(curtain_fuzz_${name} PRIVATE curtain_fuzz_targets)
    target_link_options(curtain_fuzz_${name} PRIVATE -fsanitize=fuzzer)
    curtain_warnings(curtain_fuzz_${name})
  endforeach()
  # stb_image compiled here under ASan (stb_image_instrumented.cpp says why), not UBSan:
  # on hostile bytes stb shifts negative numbers throughout, by design.
  add_library(curtain_fuzz_stb OBJECT stb_image_instrumented.cpp)
  target_link_libraries(curtain_fuzz_stb PRIVATE PkgConfig::STB)
  target_compile_options(curtain_fuzz_stb PRIVATE -fsanitize=fuzzer-no-link,address -w)
  target_link_libraries(curtain_fuzz_image PRIVATE curtain_fuzz_stb)
else()
  add_executable(curtain_fuzz_corpus_tests corpus_test.cpp strict_json_test.cpp)
  target_link_libraries(curtain_fuzz_corpus_tests PRIVATE curtain_fuzz_targets GTest::gtest_main)
  target_compile_definitions(curtain_fuzz_corpus_tests PRIVATE CURTAIN_FUZZ_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  curtain_warnings(curtain_fuzz_corpus_tests)
  gtest_discover_tests(curtain_fuzz_corpus_tests TEST_PREFIX "fuzz." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)
endif()
