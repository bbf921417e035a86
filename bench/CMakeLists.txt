# Google Benchmark microbenchmarks: speed is measured here (and by `curtain bench` and
# `curtain sweep`), never asserted in ctest.
add_executable(curtain_bench sim_stages_bench.cpp decode_bench.cpp)
target_link_libraries(curtain_bench PRIVATE curtain_sim curtain_input oscpack::oscpack benchmark::benchmark_main)
curtain_warnings(curtain_bench)
curtain_sim_numerics(curtain_bench)

# A second process that floods a port (for the loss measurement, tools/flood_loss.sh).
add_executable(curtain_udp_flood udp_flood.cpp)
target_link_libraries(curtain_udp_flood PRIVATE oscpack::oscpack)
curtain_warnings(curtain_udp_flood)

# The original Curtain's algorithm, object by object as the sketch runs it, on the
# `curtain bench` schedule, for docs/performance.md's comparison with the original.
add_executable(curtain_original_bench original_curtain.cpp)
curtain_warnings(curtain_original_bench)

# What one exact square root and one division per lane cost on this core (the floor under
# the relaxation pass, docs/performance.md).
add_executable(curtain_divider_bench divider_floor.cpp)
target_link_libraries(curtain_divider_bench PRIVATE benchmark::benchmark)
curtain_warnings(curtain_divider_bench)
