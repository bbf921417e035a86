add_executable(curtain_app_tests frame_times_test.cpp latency_histogram_test.cpp logger_test.cpp recording_test.cpp
                                 quality_controller_test.cpp refusal_log_test.cpp runtime_test.cpp thread_pool_test.cpp
                                 timeline_test.cpp tuned_overlay_test.cpp input_handoff_test.cpp bench_hands_test.cpp
                                 command_files_test.cpp sim_controller_test.cpp recorded_packets_test.cpp
                                 state_file_test.cpp source_inspector_test.cpp mouse_source_test.cpp)
# temp_dir() from the test support: a directory that no earlier process with this pid left files in.
target_link_libraries(curtain_app_tests PRIVATE curtain_runtime curtain_pcap curtain_commands_internals curtain_test_images
                      curtain_test_support GTest::gtest_main)
curtain_warnings(curtain_app_tests)
gtest_discover_tests(curtain_app_tests TEST_PREFIX "app." DISCOVERY_TIMEOUT 60 PROPERTIES LABELS threads TIMEOUT 120)

# Recorded sessions, replayed in process through ReplaySession.
add_executable(curtain_replay_tests replay_test.cpp)
target_link_libraries(curtain_replay_tests PRIVATE curtain_runtime curtain_test_support GTest::gtest_main)
curtain_warnings(curtain_replay_tests)
gtest_discover_tests(curtain_replay_tests TEST_PREFIX "replay." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 60)

# curtain monitor's lines: the decoder into MonitorPrinter, in process.
add_executable(curtain_monitor_printer_tests monitor_printer_test.cpp)
target_link_libraries(curtain_monitor_printer_tests PRIVATE curtain_monitor_printer curtain_osc_encode curtain_test_support
                      GTest::gtest_main)
curtain_warnings(curtain_monitor_printer_tests)
gtest_discover_tests(curtain_monitor_printer_tests TEST_PREFIX "app." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 60)

# The sweep's report (stage table, CSV, recommendation) on hand-made results, in process.
add_executable(curtain_sweep_report_tests sweep_report_test.cpp)
target_link_libraries(curtain_sweep_report_tests PRIVATE curtain_sweep curtain_test_support GTest::gtest_main)
curtain_warnings(curtain_sweep_report_tests)
gtest_discover_tests(curtain_sweep_report_tests TEST_PREFIX "app." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 60)

# curtain sweep --horizon: every window restarts from the reference (in process, no clock).
add_executable(curtain_sweep_horizon_tests sweep_horizon_test.cpp)
target_link_libraries(curtain_sweep_horizon_tests PRIVATE curtain_sweep GTest::gtest_main)
curtain_warnings(curtain_sweep_horizon_tests)
gtest_discover_tests(curtain_sweep_horizon_tests TEST_PREFIX "app." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)
