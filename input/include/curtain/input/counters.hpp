// Counters the input side reports in the state file and the HUD. Plain data.
#pragma once

#include <array>
#include <cstdint>

#include "curtain/input/input_def.hpp"

namespace curtain::input {

struct OscCounters {
  std::uint64_t datagrams = 0;  // UDP payloads handed to decode (live or replayed)
  std::uint64_t messages = 0;   // OSC messages found in them, bundles unpacked
  std::uint64_t malformed = 0;  // datagrams or messages that failed to parse, or had no type tags / a bad address
  std::uint64_t unknown = 0;    // well-formed messages no dialect claims, or with the wrong arguments
  // Of those, the ones whose address belongs to a dialect but whose form does not (e.g.
  // /joint with the wrong type tags, /tuio/3Dcur), per dialect.
  std::array<std::uint64_t, kDialectCount> unknown_by_dialect{};
  // Of those, the ones with a /curtain/ control address in a form curtain does not read
  // (e.g. /curtain/gravity ,s on), or a /curtain/ address that does not exist; the state
  // file shows it as unknown_by_dialect.control.
  std::uint64_t unknown_control = 0;
  std::uint64_t rejected = 0;             // from a sender outside control.allow / input.allow
  std::uint64_t oversized = 0;            // datagrams over osc.max_datagram, dropped unread
  std::uint64_t bundles = 0;              // bundles unpacked, nested ones included
  std::uint64_t invalid_coordinates = 0;  // all-zero or non-finite positions, dropped
  std::uint64_t late_frames = 0;          // TUIO frames older than the last committed one
  // TUIO 2.0 components (ptr, tok, bnd) and alive lists from a sender that has sent no
  // /tuio2/frm yet (or whose frame state was evicted), dropped.
  std::uint64_t orphaned = 0;
  // TUIO entries past 1,024 in one frame (1.1 sets, 2.0 components and alive entries),
  // dropped.
  std::uint64_t frame_overflow = 0;
  std::uint64_t queue_dropped = 0;   // samples lost because the sim's queue was full
  std::uint64_t control = 0;         // control messages honoured
  std::uint64_t out_of_range = 0;    // positions mapped far outside the world box (a forged or broken sample), dropped
  std::uint64_t kernel_dropped = 0;  // datagrams the kernel dropped because a socket's buffer was full (SO_RXQ_OVFL)
};

struct SourceCounters {
  std::uint64_t seen = 0;                                 // distinct sources ever seen
  std::uint64_t active = 0;                               // active now
  std::uint64_t appearances = 0;                          // entries, re-entries after a timeout included
  std::uint64_t evicted = 0;                              // ended because the table was full
  std::array<std::uint64_t, kDialectCount> by_dialect{};  // seen, per dialect
  std::array<std::uint64_t, kDialectCount> appearances_by_dialect{};
  std::array<std::uint64_t, kDialectCount> active_by_dialect{};
};

}  // namespace curtain::input
