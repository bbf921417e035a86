// The check behind the claim in input/include/curtain/input/osc_scan.hpp: on every packet the scan approves,
// oscpack reads the same layout (messages, addresses, type tags, and each argument at the
// same bytes). Used by the decode fuzzer on every input it makes and by a ctest over the
// saved corpus.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "curtain/input/osc_scan.hpp"

namespace curtain::fuzz {

// "" when oscpack parses `data` into exactly `layout` (what scan_layout found), else a
// line saying what differs. Only call it on packets the scan approved: on others oscpack
// may read past the buffer, which is the bug the scan exists to prevent.
std::string oscpack_disagreement(const std::uint8_t* data, std::size_t size,
                                 const std::vector<input::ScannedMessage>& layout);

}  // namespace curtain::fuzz
