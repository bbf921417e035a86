add_executable(curtain_input_tests
  filter_test.cpp
  osc_input_test.cpp
  tear_joints_test.cpp
)
target_link_libraries(curtain_input_tests PRIVATE curtain_input oscpack::oscpack GTest::gtest_main)
curtain_warnings(curtain_input_tests)
gtest_discover_tests(curtain_input_tests TEST_PREFIX "input." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 60)
