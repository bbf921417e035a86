# Tests mirror the modules; every suite goes through ctest via gtest_discover_tests.
add_subdirectory(support)
add_subdirectory(sim)
add_subdirectory(config)
add_subdirectory(app)
