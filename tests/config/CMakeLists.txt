add_executable(curtain_config_tests config_test.cpp ranges_test.cpp hostile_input_test.cpp)
# toml++ reads back what format_value writes (a string no key would accept).
target_link_libraries(curtain_config_tests PRIVATE curtain_config tomlplusplus::tomlplusplus GTest::gtest_main)
curtain_warnings(curtain_config_tests)
gtest_discover_tests(curtain_config_tests TEST_PREFIX "config." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 60)
