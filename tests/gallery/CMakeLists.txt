# Gallery operations: shipped configs, hot reload, events out, auto-reset, soak.
add_executable(curtain_gallery_tests
  auto_reset_test.cpp
  live_ops_test.cpp
  shipped_configs_test.cpp
  soak_test.cpp
)
target_link_libraries(curtain_gallery_tests PRIVATE curtain_app curtain_config curtain_test_support oscpack::oscpack
                      GTest::gtest_main)
add_dependencies(curtain_gallery_tests curtain)
curtain_warnings(curtain_gallery_tests)
gtest_discover_tests(curtain_gallery_tests TEST_PREFIX "gallery." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
