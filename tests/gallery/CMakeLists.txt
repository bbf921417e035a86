# Gallery operations in process: shipped configs, auto-reset, soak (the live server's hot
# reload, events and status lines are end to end, in tests/e2e).

# In process and on one thread: the shipped configs, auto-reset and the soaks (ReplaySession).
add_executable(curtain_gallery_tests
  auto_reset_test.cpp
  shipped_configs_test.cpp
  soak_test.cpp
)
target_link_libraries(curtain_gallery_tests PRIVATE curtain_runtime curtain_config curtain_test_support oscpack::oscpack
                      GTest::gtest_main)
add_dependencies(curtain_gallery_tests curtain)
curtain_warnings(curtain_gallery_tests)
gtest_discover_tests(curtain_gallery_tests TEST_PREFIX "gallery." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
