// The checks the fuzz targets run on each input (targets.cpp says what each checks).
// Each returns "" or a line saying what went wrong.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace curtain::fuzz {

std::string check_decode(const std::uint8_t* data, std::size_t size);   // one UDP payload
std::string check_capture(const std::uint8_t* data, std::size_t size);  // a pcap or pcapng file
std::string check_config(const std::uint8_t* data, std::size_t size);   // TOML or --set lines
std::string check_monitor(const std::uint8_t* data, std::size_t size);  // one UDP payload, as monitor prints it
std::string check_image(const std::uint8_t* data, std::size_t size);    // a PNG or JPEG file, as render.texture

}  // namespace curtain::fuzz
