add_executable(curtain_sim_tests
  bounded_pointers_test.cpp
  cloth_test.cpp
  fixed_step_test.cpp
  floor_pin_test.cpp
  invariants_test.cpp
  metrics_test.cpp
  pointer_test.cpp
  properties_test.cpp
  simd_test.cpp
  simulation_test.cpp
  smooth_profile_test.cpp
  stability_test.cpp
)
target_link_libraries(curtain_sim_tests PRIVATE curtain_sim curtain_sim_internals curtain_test_root GTest::gtest_main Threads::Threads)
curtain_warnings(curtain_sim_tests)
# The kernel tests compute the scalar rule themselves: with the sim's numerics.
curtain_sim_numerics(curtain_sim_tests)
# On a native build with libhwy installed, the sim's CPU check is compared with Highway's.
if(NOT CMAKE_CROSSCOMPILING)
  find_package(hwy CONFIG QUIET)
  if(TARGET hwy::hwy)
    target_link_libraries(curtain_sim_tests PRIVATE hwy::hwy)
    target_compile_definitions(curtain_sim_tests PRIVATE CURTAIN_TEST_AGAINST_HWY)
  endif()
endif()
gtest_discover_tests(curtain_sim_tests TEST_PREFIX "sim." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

# No fused multiply-add or approximation anywhere in the sim, the vector kernels present,
# and nothing newer than SSE2 in the x86-64 baseline (check_instructions.sh).
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  set(curtain_sim_arch x86_64)
elseif(CMAKE_SYSTEM_PROCESSOR MATCHES "^(aarch64|arm64)$")
  set(curtain_sim_arch aarch64)
endif()
if(curtain_sim_arch AND CMAKE_OBJDUMP)
  add_test(NAME sim.instructions
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_instructions.sh ${CMAKE_OBJDUMP} $<TARGET_FILE:curtain_sim>
                   ${curtain_sim_arch})
  set_tests_properties(sim.instructions PROPERTIES TIMEOUT 60)
endif()

# The invariant checks are in the library exactly when CURTAIN_SIM_ASSERTS says: off, no
# code of the sim refers to the failure function (check_asserts.sh).
if(CMAKE_NM)
  add_test(NAME sim.asserts_compiled_as_configured
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_asserts.sh ${CMAKE_NM} $<TARGET_FILE:curtain_sim>
                   $<IF:$<BOOL:${CURTAIN_SIM_ASSERTS}>,on,off>)
  set_tests_properties(sim.asserts_compiled_as_configured PROPERTIES TIMEOUT 60)
endif()

# Under qemu (the aarch64 preset) SVE runs at the emulated CPU's vector length, 512 bits by
# default; the kernels are run again at the shortest and the longest SVE allows.
if(CMAKE_CROSSCOMPILING AND curtain_sim_arch STREQUAL "aarch64" AND CMAKE_CROSSCOMPILING_EMULATOR MATCHES "qemu")
  list(GET CMAKE_CROSSCOMPILING_EMULATOR 0 qemu)
  list(SUBLIST CMAKE_CROSSCOMPILING_EMULATOR 1 -1 qemu_args)
  foreach(bytes 16 256)
    math(EXPR bits "${bytes} * 8")
    add_test(NAME sim.kernels_at_sve_length_${bits}
             COMMAND ${qemu} -cpu max,sve-default-vector-length=${bytes} ${qemu_args}
                     $<TARGET_FILE:curtain_sim_tests> --gtest_filter=Available/Kernel.*)
    set_tests_properties(sim.kernels_at_sve_length_${bits} PROPERTIES TIMEOUT 300)
  endforeach()
endif()
