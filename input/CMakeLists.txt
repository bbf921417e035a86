# input/: OSC decoding, dialect adapters, per-source pointers; sockets and pcap in their
# own targets so the decoder stays testable without either.

# Settings and addresses only: what config/ needs to describe the input side.
# One public include folder for the module (include/curtain/input/); the sources and the
# headers only they use (osc_message.hpp) in src/.
add_library(curtain_input_defs STATIC
  src/input_def.cpp
  src/homography.cpp
  src/net_address.cpp
)
target_include_directories(curtain_input_defs PUBLIC include)
target_link_libraries(curtain_input_defs PUBLIC curtain_sim)
curtain_warnings(curtain_input_defs)

# OSC encoding (osc_encode.hpp): element sizes, the message builder, the messages curtain
# sends. No dependencies, so the scan, the pcap origin marker and the app share it.
add_library(curtain_osc_encode STATIC src/osc_encode.cpp)
target_include_directories(curtain_osc_encode PUBLIC include)
curtain_warnings(curtain_osc_encode)

# pcap recording and reading (libpcap), used by --record and `curtain replay`.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/pcap/CMakeLists.txt)
  add_subdirectory(pcap)
endif()

# The decode entry, dialects and sources: no sockets, no clock. oscpack stays PRIVATE.
add_library(curtain_input STATIC
  src/calibrator.cpp          # curtain calibrate's target sequence (no clock: fed sample times)
  src/osc_decoder.cpp         # decode entry, dispatch, the skeleton bridges, /curtain/*
  src/osc_decoder_custom.cpp  # the config's [custom.<name>] mappings
  src/osc_decoder_tuio.cpp    # TUIO 1.1 and 2.0
  src/osc_scan.cpp
  src/source_tracker.cpp
)
target_link_libraries(curtain_input PUBLIC curtain_input_defs curtain_osc_encode curtain_sim PRIVATE oscpack::oscpack)
curtain_warnings(curtain_input)
curtain_exact_float(curtain_input)

# The live listener: Asio sockets on one network thread. Asio stays PRIVATE.
add_library(curtain_input_net STATIC src/udp_listener.cpp)
target_link_libraries(curtain_input_net PUBLIC curtain_input curtain_util PRIVATE asio::asio Threads::Threads)
curtain_warnings(curtain_input_net)
