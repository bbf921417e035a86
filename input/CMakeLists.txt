# input/: OSC decoding, dialect adapters, per-source pointers; sockets and pcap in their
# own targets so the decoder stays testable without either.

# Settings and addresses only: what config/ needs to describe the input side.
add_library(curtain_input_defs STATIC
  defs.cpp
  net_address.cpp
)
target_include_directories(curtain_input_defs PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(curtain_input_defs PUBLIC curtain_sim)
curtain_warnings(curtain_input_defs)

# pcap recording and reading (libpcap), used by --record and `curtain replay`.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/pcap/CMakeLists.txt)
  add_subdirectory(pcap)
endif()
