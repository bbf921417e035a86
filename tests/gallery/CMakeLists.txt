# Gallery operations in process: shipped configs, auto-reset, soak (the live server's hot
# reload, events and status lines are end to end, in tests/e2e).

# The season soak's driver: days of visitors through the live path on a virtual clock
# (week_soak.hpp), for the ctest below and bench/week_soak.sh.
add_library(curtain_week_soak_driver STATIC week_soak.cpp)
target_link_libraries(curtain_week_soak_driver PUBLIC curtain_runtime curtain_config)
curtain_warnings(curtain_week_soak_driver)
# bench/week_soak.sh times it (docs/performance.md): it keeps the build type's flags.
set_target_properties(curtain_week_soak_driver PROPERTIES CURTAIN_TIMED ON)

add_executable(curtain_week_soak week_soak_main.cpp)
target_link_libraries(curtain_week_soak PRIVATE curtain_week_soak_driver)
curtain_warnings(curtain_week_soak)

# In process: the shipped configs, auto-reset and the soaks (ReplaySession; the week soak
# with the recording, whose file shifter is the one other thread).
add_executable(curtain_gallery_tests
  auto_reset_test.cpp
  shipped_configs_test.cpp
  soak_test.cpp
  week_soak_test.cpp
)
target_link_libraries(curtain_gallery_tests PRIVATE curtain_runtime curtain_config curtain_week_soak_driver curtain_test_support
                      oscpack::oscpack GTest::gtest_main)
add_dependencies(curtain_gallery_tests curtain)
curtain_warnings(curtain_gallery_tests)
gtest_discover_tests(curtain_gallery_tests TEST_PREFIX "gallery." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
