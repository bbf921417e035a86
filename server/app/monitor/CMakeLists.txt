# The lines `curtain monitor` prints, without its sockets or threads: the `monitor` fuzz
# target drives it through the decode entry too.
add_library(curtain_monitor_printer STATIC src/monitor_printer.cpp)
target_include_directories(curtain_monitor_printer PUBLIC include)
target_link_libraries(curtain_monitor_printer PUBLIC curtain_config curtain_input PRIVATE curtain_util)
curtain_warnings(curtain_monitor_printer)
