# pcap recording and replay (docs/architecture.md, Recording and replay): the writer behind --record and the reader
# behind `curtain replay`. libpcap stays PRIVATE; users see only pcap_file.hpp.
add_library(curtain_pcap STATIC
  src/pcap_file.cpp
)
target_include_directories(curtain_pcap PUBLIC include)
# The origin marker is an OSC message, built by the oscpack-free encoder.
target_link_libraries(curtain_pcap PUBLIC curtain_util PRIVATE curtain_osc_encode PkgConfig::PCAP)
# The version text the origin marker carries ("curtain 0.1.0").
target_compile_definitions(curtain_pcap PRIVATE CURTAIN_VERSION_TEXT="curtain ${PROJECT_VERSION}")
curtain_warnings(curtain_pcap)
