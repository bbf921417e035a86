# Tests mirror the modules; every suite goes through ctest via gtest_discover_tests.
add_subdirectory(sim)
