add_executable(curtain_input_tests
  accounting_test.cpp
  calibration_test.cpp
  custom_examples_test.cpp
  filter_test.cpp
  net_address_test.cpp
  numbers_test.cpp
  osc_decoder_test.cpp
  tear_joints_test.cpp
  udp_listener_test.cpp
)
target_link_libraries(curtain_input_tests PRIVATE curtain_input curtain_test_root oscpack::oscpack GTest::gtest_main)
# udp_listener_test.cpp drives the live listener on loopback.
target_link_libraries(curtain_input_tests PRIVATE curtain_input_net)
# custom_examples_test.cpp loads the shipped config/custom-*.toml.
target_link_libraries(curtain_input_tests PRIVATE curtain_config)
# calibration_test.cpp takes a still hand's jitter from a shipped session.
target_link_libraries(curtain_input_tests PRIVATE curtain_pcap)
target_compile_definitions(curtain_input_tests PRIVATE CURTAIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
curtain_warnings(curtain_input_tests)
gtest_discover_tests(curtain_input_tests TEST_PREFIX "input." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 60)

# Every bridge's emulator (tests/support/bridge_emulators.cpp) through the decode entry,
# and the forms around them: modes, user events, wrong forms, TUIO's rules, custom mappings.
add_executable(curtain_bridge_tests bridges_test.cpp)
target_link_libraries(curtain_bridge_tests PRIVATE curtain_input curtain_test_root curtain_test_bridges oscpack::oscpack GTest::gtest_main)
curtain_warnings(curtain_bridge_tests)
gtest_discover_tests(curtain_bridge_tests TEST_PREFIX "input." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 60)
