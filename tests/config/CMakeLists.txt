add_executable(curtain_config_tests config_test.cpp ranges_test.cpp hostile_input_test.cpp outputs_test.cpp save_test.cpp
                                    save_property_test.cpp)
# toml++ reads back what the saver wrote, as curtain reads a config; temp_dir() holds the files.
target_link_libraries(curtain_config_tests
  PRIVATE curtain_config curtain_test_support tomlplusplus::tomlplusplus GTest::gtest_main)
curtain_warnings(curtain_config_tests)
gtest_discover_tests(curtain_config_tests TEST_PREFIX "config." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 60)
