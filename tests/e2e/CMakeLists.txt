# End to end: the curtain executable (and the package, the units) driven from outside as a
# user, a technician, an administrator or a hostile neighbour drives it. In-process suites
# live beside their modules (tests/<module>/); tests/README.md says where a new test goes.

# One e2e executable: its sources, what it links besides GTest::gtest_main, its tests'
# prefix (default `e2e.`), labels and TIMEOUT (seconds, for every test it discovers). It
# builds after `curtain`, which its tests start.
function(curtain_e2e_test name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "PREFIX;TIMEOUT" "SOURCES;LIBS;LABELS")
  if(NOT arg_SOURCES OR NOT arg_TIMEOUT OR NOT arg_LABELS)
    message(FATAL_ERROR "curtain_e2e_test(${name}): SOURCES, LABELS and TIMEOUT are required")
  endif()
  if(NOT arg_PREFIX)
    set(arg_PREFIX "e2e.")
  endif()
  add_executable(${name} ${arg_SOURCES})
  target_link_libraries(${name} PRIVATE ${arg_LIBS} GTest::gtest_main)
  add_dependencies(${name} curtain)
  curtain_warnings(${name})
  gtest_discover_tests(${name} TEST_PREFIX "${arg_PREFIX}" DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${arg_TIMEOUT})
  curtain_test_labels(${name} ${arg_LABELS})
endfunction()

# The command line: every command, its options and exit codes, output files, the units.
curtain_e2e_test(curtain_cli_tests SOURCES cli_test.cpp output_files_test.cpp service_notify_test.cpp service_test.cpp
                 LIBS curtain_test_support LABELS e2e threads TIMEOUT 240)

# Live runs driven by outside clients (liblo, oscdump, tcpdump), and record/replay.
curtain_e2e_test(curtain_osc_e2e_tests SOURCES osc_e2e_test.cpp
                 LIBS curtain_test_support curtain_pcap curtain_osc_encode LABELS e2e threads TIMEOUT 240)

# OSC clients as people write them (oscsend with each type letter, python3-liblo, Pd's
# packOSC, four npm libraries in tests/npm), a status reply where oscdump listens, and a
# held TUIO cursor replayed from a recording.
curtain_e2e_test(curtain_osc_clients_tests SOURCES osc_clients_test.cpp
                 LIBS curtain_test_support curtain_test_bridges curtain_pcap LABELS e2e threads TIMEOUT 240)

# Latency from a datagram's arrival to its substep (and frame, in a window under Xvfb): a
# hand at 60 Hz over loopback into curtain run, and the run replayed (figures are never
# asserted: bench/latency.sh).
curtain_e2e_test(curtain_latency_tests SOURCES latency_test.cpp
                 LIBS curtain_test_support curtain_osc_encode LABELS e2e threads TIMEOUT 240)
if(TARGET curtain_render)
  target_compile_definitions(curtain_latency_tests PRIVATE CURTAIN_TEST_WINDOW=1)
endif()

# Pure Data (Debian's puredata-core, pd -nogui -batch) as a third-party client: a patch
# the test writes sends TUIO 1.1 and /curtain/pointer through [oscformat] and [netsend].
curtain_e2e_test(curtain_pd_client_tests SOURCES pd_client_test.cpp
                 LIBS curtain_test_support LABELS e2e threads TIMEOUT 240)

# Every emulated bridge live over UDP into a recording, and the recording replayed.
curtain_e2e_test(curtain_bridges_e2e_tests SOURCES bridges_e2e_test.cpp
                 LIBS curtain_test_support curtain_test_bridges LABELS e2e TIMEOUT 120)

# curtain sweep: the command end to end, and the report's front and recommendation.
curtain_e2e_test(curtain_sweep_tests SOURCES sweep_test.cpp
                 LIBS curtain_sweep curtain_test_support LABELS e2e TIMEOUT 240)
target_compile_definitions(curtain_sweep_tests PRIVATE
  CURTAIN_SESSIONS_DIR="${PROJECT_SOURCE_DIR}/tests/data/sessions")

# The window driven by real X input (xdotool) on Xvfb, and running with no display at all.
if(TARGET curtain_render)
  # stb_image: the fullscreen tests read the screenshot's pixels.
  curtain_e2e_test(curtain_window_e2e_tests SOURCES window_e2e_test.cpp
                   LIBS curtain_test_window PkgConfig::STB LABELS e2e threads window TIMEOUT 240)
  target_compile_definitions(curtain_window_e2e_tests PRIVATE
    CURTAIN_MOUSE_DRAG_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/mouse_drag.sh")

  # What a technician touches, as a person does it (xdotool, one motion a frame, under
  # openbox): the panel's sliders, title bar and typed values, the HUD, the overlay's labels.
  curtain_e2e_test(curtain_technician_window_tests SOURCES technician_window_test.cpp
                   LIBS curtain_test_window LABELS e2e threads window TIMEOUT 120)

  # The raw-input overlay and calibrate's targets, read back from a real window's screenshot.
  curtain_e2e_test(curtain_input_overlay_window_tests SOURCES input_overlay_window_test.cpp
                   LIBS curtain_test_support PkgConfig::STB LABELS e2e threads window TIMEOUT 240)

  # Projection mapping: corner pin, grid, blend and warp mode, read back from the X
  # server's pixels (xwd, x11-apps) and from --headless --screenshot.
  curtain_e2e_test(curtain_projection_e2e_tests SOURCES projection_e2e_test.cpp
                   LIBS curtain_test_window PkgConfig::STB LABELS e2e threads window TIMEOUT 120)
endif()

# A hostile neighbour on the LAN: malformed, forged and flooding datagrams, corrupt
# captures, a heavy config and hostile or heavy images, against the real executable.
# Label `hostile`: under TSan (tools/test) the floods run one at a time, since they need
# both cores to be read as fast as they are sent.
curtain_e2e_test(curtain_hostile_tests SOURCES hostile_image_test.cpp hostile_input_test.cpp
                 LIBS curtain_test_images curtain_test_support curtain_pcap LABELS e2e threads hostile TIMEOUT 240)

# curtain calibrate (from a recording, and live from python3-liblo) and curtain monitor
# (its JSON lines against the transform): a synthetic visitor with a real still hand's
# jitter from a shipped session.
curtain_e2e_test(curtain_calibration_e2e_tests SOURCES calibration_e2e_test.cpp
                 LIBS curtain_input curtain_pcap curtain_osc_encode curtain_test_support
                 LABELS e2e threads TIMEOUT 240)

# The Debian package (cmake/CurtainPackage.cmake) built from this tree, lintian, and as
# root apt-get install, use and purge on this machine.
curtain_e2e_test(curtain_package_tests SOURCES package_test.cpp
                 LIBS curtain_test_support PREFIX package. LABELS package TIMEOUT 300)
target_compile_definitions(curtain_package_tests PRIVATE CURTAIN_BINARY_DIR="${PROJECT_BINARY_DIR}")

# Faults a venue has (a late network, a frozen process, a full disk) against the real
# executable, in namespaces of the test's own where it needs them.
curtain_e2e_test(curtain_faults_e2e_tests SOURCES faults_e2e_test.cpp
                 LIBS curtain_pcap curtain_test_support LABELS e2e threads TIMEOUT 120)

# Gallery operations on the live server (hot reload, events to oscdump, status lines):
# more than one thread.
curtain_e2e_test(curtain_gallery_live_tests SOURCES live_ops_test.cpp
                 LIBS curtain_test_support PREFIX gallery. LABELS threads TIMEOUT 300)
