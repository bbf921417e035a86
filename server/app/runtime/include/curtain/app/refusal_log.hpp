// The log lines of messages curtain refused (counted in osc.unknown): the first of each
// (sender, address, type tags) gets one line at once, naming what arrived, the form that
// address takes and the counter it went to; after that, at most one line a minute per
// sender with how many more it refused. Memory is bounded: a hostile sender that varies
// its addresses fills kMaxForms forms (one line says so), and is then counted and summed
// up, not logged line by line. Plain data: no clock, no lock (InputHandoff holds it under
// its decode lock); times are run time, the stamps the decoder uses.
#pragma once

#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "curtain/input/osc_decoder.hpp"

namespace curtain::app {

class RefusalLog {
 public:
  static constexpr std::size_t kMaxForms = 1024;   // (sender, address, tags) remembered
  static constexpr std::size_t kMaxSenders = 256;  // senders with a count of their own
  static constexpr std::int64_t kSummaryEveryNs = 60'000'000'000;

  // One refused message, at its datagram's run time.
  void refused(const input::UnrecognisedMessage& message);
  // The lines due at run time `now_ns`: first sightings, then each sender's count since
  // its last line once a minute has passed (every count at once when `flush`: the end).
  std::vector<std::string> take(std::int64_t now_ns, bool flush = false);

  // The line for one refusal: what arrived, the form the address takes, the counter.
  static std::string describe(const input::UnrecognisedMessage& message);

 private:
  struct SenderCount {
    std::uint64_t since = 0;   // refused since its last line
    std::int64_t line_ns = 0;  // when its last line was written
    std::string last;          // the newest one refused, "address ,tags (counter)"
  };
  SenderCount& sender_count(const input::Sender& sender, std::int64_t t);

  std::set<std::string> forms_;
  bool forms_full_said_ = false;
  std::map<std::uint64_t, SenderCount> senders_;  // by address << 16 | port
  SenderCount others_;                            // senders past kMaxSenders, together
  std::vector<std::string> lines_;                // not yet taken
};

}  // namespace curtain::app
