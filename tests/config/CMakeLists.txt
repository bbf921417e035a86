add_executable(curtain_config_tests config_test.cpp ranges_test.cpp hostile_input_test.cpp)
target_link_libraries(curtain_config_tests PRIVATE curtain_config GTest::gtest_main)
curtain_warnings(curtain_config_tests)
gtest_discover_tests(curtain_config_tests TEST_PREFIX "config." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 60)
