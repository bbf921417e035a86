# pcap recording and replay: round trips, outside tools (tcpdump, tshark, editcap), every
# link type, damaged files, and the shipped session recordings.
add_executable(curtain_pcap_tests pcap_test.cpp)
# libpcap directly as well: the tests write captures of other link types themselves.
target_link_libraries(curtain_pcap_tests PRIVATE curtain_pcap curtain_test_support PkgConfig::PCAP
                      GTest::gtest_main)
target_compile_definitions(curtain_pcap_tests PRIVATE
                           CURTAIN_SESSIONS_DIR="${PROJECT_SOURCE_DIR}/tests/data/sessions")
curtain_warnings(curtain_pcap_tests)
gtest_discover_tests(curtain_pcap_tests TEST_PREFIX "pcap." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 60)
