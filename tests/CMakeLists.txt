# Tests mirror the modules; every suite goes through ctest via gtest_discover_tests. Every
# test has a TIMEOUT (PROPERTIES TIMEOUT at each discovery), sized at about ten times its
# suite's slowest case, so a regression that hangs fails in minutes instead of stalling CI.
add_subdirectory(support)
add_subdirectory(sim)
add_subdirectory(config)
add_subdirectory(app)
foreach(module input pcap render gallery fuzz)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
