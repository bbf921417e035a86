// OSC messages curtain sends: Synapse keep-alives, status replies and events. Built
// with oscpack's OutboundPacketStream; no sockets here.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace curtain::input {

using Bytes = std::vector<std::uint8_t>;

// "/<joint>_trackjointpos ,i 3": keeps Synapse streaming screen coordinates for 3.1 s.
Bytes synapse_keepalive(std::string_view joint);

struct StatusSummary {
  double sim_time_s = 0.0;
  double fps = 0.0;
  std::int32_t active_sources = 0;
  std::int32_t links_torn = 0;
  std::int32_t links_total = 0;
  double dropped_time_s = 0.0;
  std::string state_json;  // the state file's JSON, for tools that want everything
};
// "/curtain/status ,ffiiifs sim_time_s fps active_sources links_torn links_total dropped_s json"
Bytes status_reply(const StatusSummary& s);

// "/curtain/tear ,iff count x y": tears of one frame and their centroid in world px.
Bytes tear_event(std::int32_t count, float x, float y);
// "/curtain/pointer/enter ,ss id dialect" and ".../leave".
Bytes pointer_event(bool entered, std::string_view id, std::string_view dialect);
// "/curtain/reset" (no arguments): the cloth was restarted.
Bytes reset_event();

}  // namespace curtain::input
