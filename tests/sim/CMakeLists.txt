add_executable(curtain_sim_tests
  bounded_pointers_test.cpp
  fixed_step_test.cpp
  floor_pin_test.cpp
  pointer_test.cpp
  properties_test.cpp
  simulation_test.cpp
  smooth_profile_test.cpp
  stability_test.cpp
)
target_link_libraries(curtain_sim_tests PRIVATE curtain_sim curtain_test_root GTest::gtest_main)
curtain_warnings(curtain_sim_tests)
gtest_discover_tests(curtain_sim_tests TEST_PREFIX "sim." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
