# End to end: the curtain executable (and the package, the units) driven from outside as a
# user, a technician, an administrator or a hostile neighbour drives it. In-process suites
# live beside their modules (tests/<module>/); tests/README.md says where a new test goes.

# The command line: every command, its options and exit codes, output files, the units.
add_executable(curtain_cli_tests cli_test.cpp output_files_test.cpp service_notify_test.cpp service_test.cpp)
target_link_libraries(curtain_cli_tests PRIVATE curtain_test_support GTest::gtest_main)
add_dependencies(curtain_cli_tests curtain)
curtain_warnings(curtain_cli_tests)
gtest_discover_tests(curtain_cli_tests TEST_PREFIX "e2e." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 240)
curtain_test_labels(curtain_cli_tests e2e threads)

# Live runs driven by outside clients (liblo, oscdump, tcpdump), and record/replay.
add_executable(curtain_osc_e2e_tests osc_e2e_test.cpp)
target_link_libraries(curtain_osc_e2e_tests PRIVATE curtain_test_support curtain_pcap curtain_osc_encode GTest::gtest_main)
add_dependencies(curtain_osc_e2e_tests curtain)
curtain_warnings(curtain_osc_e2e_tests)
gtest_discover_tests(curtain_osc_e2e_tests TEST_PREFIX "e2e." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 240)
curtain_test_labels(curtain_osc_e2e_tests e2e threads)

# OSC clients as people write them (oscsend with each type letter, python3-liblo, Pd's
# packOSC, four npm libraries in tests/npm), a status reply where oscdump listens, and a
# held TUIO cursor replayed from a recording.
add_executable(curtain_osc_clients_tests osc_clients_test.cpp)
target_link_libraries(curtain_osc_clients_tests PRIVATE curtain_test_support curtain_test_bridges curtain_pcap
                                                        GTest::gtest_main)
add_dependencies(curtain_osc_clients_tests curtain)
curtain_warnings(curtain_osc_clients_tests)
gtest_discover_tests(curtain_osc_clients_tests TEST_PREFIX "e2e." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 240)
curtain_test_labels(curtain_osc_clients_tests e2e threads)

# Latency from a datagram's arrival to its substep (and frame, in a window under Xvfb): a
# hand at 60 Hz over loopback into curtain run, and the run replayed (figures are never
# asserted: bench/latency.sh).
add_executable(curtain_latency_tests latency_test.cpp)
target_link_libraries(curtain_latency_tests PRIVATE curtain_test_support curtain_osc_encode GTest::gtest_main)
if(TARGET curtain_render)
  target_compile_definitions(curtain_latency_tests PRIVATE CURTAIN_TEST_WINDOW=1)
endif()
add_dependencies(curtain_latency_tests curtain)
curtain_warnings(curtain_latency_tests)
gtest_discover_tests(curtain_latency_tests TEST_PREFIX "e2e." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 240)
curtain_test_labels(curtain_latency_tests e2e threads)

# Pure Data (Debian's puredata-core, pd -nogui -batch) as a third-party client: a patch
# the test writes sends TUIO 1.1 and /curtain/pointer through [oscformat] and [netsend].
add_executable(curtain_pd_client_tests pd_client_test.cpp)
target_link_libraries(curtain_pd_client_tests PRIVATE curtain_test_support GTest::gtest_main)
add_dependencies(curtain_pd_client_tests curtain)
curtain_warnings(curtain_pd_client_tests)
gtest_discover_tests(curtain_pd_client_tests TEST_PREFIX "e2e." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 240)
curtain_test_labels(curtain_pd_client_tests e2e threads)

# Every emulated bridge live over UDP into a recording, and the recording replayed.
add_executable(curtain_bridges_e2e_tests bridges_e2e_test.cpp)
target_link_libraries(curtain_bridges_e2e_tests PRIVATE curtain_test_support curtain_test_bridges GTest::gtest_main)
add_dependencies(curtain_bridges_e2e_tests curtain)
curtain_warnings(curtain_bridges_e2e_tests)
gtest_discover_tests(curtain_bridges_e2e_tests TEST_PREFIX "e2e." DISCOVERY_TIMEOUT 60 PROPERTIES LABELS e2e TIMEOUT 120)

# curtain sweep: the command end to end, and the report's front and recommendation.
add_executable(curtain_sweep_tests sweep_test.cpp)
target_link_libraries(curtain_sweep_tests PRIVATE curtain_sweep curtain_test_support GTest::gtest_main)
target_compile_definitions(curtain_sweep_tests PRIVATE
  CURTAIN_SESSIONS_DIR="${PROJECT_SOURCE_DIR}/tests/data/sessions")
add_dependencies(curtain_sweep_tests curtain)
curtain_warnings(curtain_sweep_tests)
gtest_discover_tests(curtain_sweep_tests TEST_PREFIX "e2e." DISCOVERY_TIMEOUT 60 PROPERTIES LABELS e2e TIMEOUT 240)

# The window driven by real X input (xdotool) on Xvfb, and running with no display at all.
if(TARGET curtain_render)
  add_executable(curtain_window_e2e_tests window_e2e_test.cpp)
  # stb_image: the fullscreen tests read the screenshot's pixels.
  target_link_libraries(curtain_window_e2e_tests PRIVATE curtain_test_window PkgConfig::STB GTest::gtest_main)
  target_compile_definitions(curtain_window_e2e_tests PRIVATE
    CURTAIN_MOUSE_DRAG_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/mouse_drag.sh")
  add_dependencies(curtain_window_e2e_tests curtain)
  curtain_warnings(curtain_window_e2e_tests)
  gtest_discover_tests(curtain_window_e2e_tests TEST_PREFIX "e2e." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 240)
  curtain_test_labels(curtain_window_e2e_tests e2e threads window)

  # What a technician touches, as a person does it (xdotool, one motion a frame, under
  # openbox): the panel's sliders, title bar and typed values, the HUD, the overlay's labels.
  add_executable(curtain_technician_window_tests technician_window_test.cpp)
  target_link_libraries(curtain_technician_window_tests PRIVATE curtain_test_window GTest::gtest_main)
  add_dependencies(curtain_technician_window_tests curtain)
  curtain_warnings(curtain_technician_window_tests)
  gtest_discover_tests(curtain_technician_window_tests TEST_PREFIX "e2e." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)
  curtain_test_labels(curtain_technician_window_tests e2e threads window)

  # The raw-input overlay and calibrate's targets, read back from a real window's screenshot.
  add_executable(curtain_input_overlay_window_tests input_overlay_window_test.cpp)
  target_link_libraries(curtain_input_overlay_window_tests PRIVATE curtain_test_support PkgConfig::STB GTest::gtest_main)
  add_dependencies(curtain_input_overlay_window_tests curtain)
  curtain_warnings(curtain_input_overlay_window_tests)
  gtest_discover_tests(curtain_input_overlay_window_tests TEST_PREFIX "e2e." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 240)
  curtain_test_labels(curtain_input_overlay_window_tests e2e threads window)

  # Projection mapping: corner pin, grid, blend and warp mode, read back from the X
  # server's pixels (xwd, x11-apps) and from --headless --screenshot.
  add_executable(curtain_projection_e2e_tests projection_e2e_test.cpp)
  target_link_libraries(curtain_projection_e2e_tests PRIVATE curtain_test_support PkgConfig::STB GTest::gtest_main)
  add_dependencies(curtain_projection_e2e_tests curtain)
  curtain_warnings(curtain_projection_e2e_tests)
  gtest_discover_tests(curtain_projection_e2e_tests TEST_PREFIX "e2e." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)
  curtain_test_labels(curtain_projection_e2e_tests e2e threads window)
endif()

# A hostile neighbour on the LAN: malformed, forged and flooding datagrams, corrupt
# captures, a heavy config and hostile or heavy images, against the real executable.
add_executable(curtain_hostile_tests hostile_image_test.cpp hostile_input_test.cpp)
target_link_libraries(curtain_hostile_tests PRIVATE curtain_test_images curtain_test_support curtain_pcap GTest::gtest_main)
add_dependencies(curtain_hostile_tests curtain)
curtain_warnings(curtain_hostile_tests)
# Label `hostile`: under TSan (tools/test) the floods run one at a time, since they need
# both cores to be read as fast as they are sent.
gtest_discover_tests(curtain_hostile_tests TEST_PREFIX "e2e." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 240)
curtain_test_labels(curtain_hostile_tests e2e threads hostile)

# curtain calibrate (from a recording, and live from python3-liblo) and curtain monitor
# (its JSON lines against the transform): a synthetic visitor with a real still hand's
# jitter from a shipped session.
add_executable(curtain_calibration_e2e_tests calibration_e2e_test.cpp)
target_link_libraries(curtain_calibration_e2e_tests
  PRIVATE curtain_input curtain_pcap curtain_osc_encode curtain_test_support GTest::gtest_main)
add_dependencies(curtain_calibration_e2e_tests curtain)
curtain_warnings(curtain_calibration_e2e_tests)
gtest_discover_tests(curtain_calibration_e2e_tests TEST_PREFIX "e2e." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 240)
curtain_test_labels(curtain_calibration_e2e_tests e2e threads)

# The Debian package (cmake/CurtainPackage.cmake) built from this tree, lintian, and as
# root apt-get install, use and purge on this machine.
add_executable(curtain_package_tests package_test.cpp)
target_link_libraries(curtain_package_tests PRIVATE curtain_test_support GTest::gtest_main)
target_compile_definitions(curtain_package_tests PRIVATE CURTAIN_BINARY_DIR="${PROJECT_BINARY_DIR}")
add_dependencies(curtain_package_tests curtain)
curtain_warnings(curtain_package_tests)
gtest_discover_tests(curtain_package_tests TEST_PREFIX "package." DISCOVERY_TIMEOUT 60 PROPERTIES LABELS package TIMEOUT 300)

# Faults a venue has (a late network, a frozen process, a full disk) against the real
# executable, in namespaces of the test's own where it needs them.
add_executable(curtain_faults_e2e_tests faults_e2e_test.cpp)
target_link_libraries(curtain_faults_e2e_tests PRIVATE curtain_pcap curtain_test_support GTest::gtest_main)
add_dependencies(curtain_faults_e2e_tests curtain)
curtain_warnings(curtain_faults_e2e_tests)
gtest_discover_tests(curtain_faults_e2e_tests TEST_PREFIX "e2e." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)
curtain_test_labels(curtain_faults_e2e_tests e2e threads)

# Gallery operations on the live server (hot reload, events to oscdump, status lines):
# more than one thread.
add_executable(curtain_gallery_live_tests live_ops_test.cpp)
target_link_libraries(curtain_gallery_live_tests PRIVATE curtain_test_support GTest::gtest_main)
add_dependencies(curtain_gallery_live_tests curtain)
curtain_warnings(curtain_gallery_live_tests)
gtest_discover_tests(curtain_gallery_live_tests TEST_PREFIX "gallery." DISCOVERY_TIMEOUT 60
                     PROPERTIES LABELS threads TIMEOUT 300)
