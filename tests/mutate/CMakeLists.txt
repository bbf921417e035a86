# tools/mutate --generate (mutate_test.py): one ctest per test class. Python 3.11 for
# tomllib; the end-to-end class builds its fixture project with g++ about 25 times.
find_package(Python3 3.11 COMPONENTS Interpreter)
if(NOT Python3_Interpreter_FOUND)
  message(STATUS "Python 3.11 not found: the mutate.* tests are not registered")
  return()
endif()

foreach(suite Tokenizer Sites Draw EndToEnd)
  add_test(NAME mutate.${suite}
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/mutate_test.py ${suite}Test)
endforeach()
set_tests_properties(mutate.Tokenizer mutate.Sites mutate.Draw PROPERTIES LABELS mutate TIMEOUT 60)
set_tests_properties(mutate.EndToEnd PROPERTIES LABELS mutate TIMEOUT 300)
