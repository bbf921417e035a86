# Gallery operations: shipped configs, hot reload, events out, auto-reset, soak.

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

# The live server (hot reload, events to oscdump, status lines): more than one thread.
add_executable(curtain_gallery_live_tests live_ops_test.cpp)
target_link_libraries(curtain_gallery_live_tests PRIVATE curtain_test_support GTest::gtest_main)
add_dependencies(curtain_gallery_live_tests curtain)
curtain_warnings(curtain_gallery_live_tests)
gtest_discover_tests(curtain_gallery_live_tests TEST_PREFIX "gallery." DISCOVERY_TIMEOUT 60
                     PROPERTIES LABELS threads TIMEOUT 300)
