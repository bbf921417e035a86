// The one decode entry for OSC datagrams, live or replayed: decode(bytes, size, sender,
// arrival). Bytes are validated (osc_scan.hpp), parsed with oscpack behind a guard that
// catches every osc::Exception, and dispatched by address to the dialect adapters:
//
//   Synapse        /<joint>_pos_screen ,fff        (bundled or bare; /tracking_skeleton)
//   OSCeleton      /joint ,sifff, /new_user, /new_skel, /lost_user
//   TUIO 1.1       /tuio/2Dcur source|alive|set|fseq, committed on fseq
//   KinectV2-OSC   /bodies/{id}/joints/{Joint} ,fff[s]
//   generic        /curtain/pointer ,sff[i] id x y [action]
//   control        /curtain/reset, /curtain/gravity ,i, /curtain/status, /curtain/set ,ss
//
// No socket, clock or thread here; the caller serialises calls.
#pragma once

#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "input/counters.hpp"
#include "input/defs.hpp"
#include "input/source_tracker.hpp"

namespace curtain::input {

struct ControlRequest {
  enum class Kind { reset, gravity, status, set };
  Kind kind = Kind::status;
  int value = 0;          // gravity: 0 off, otherwise on
  std::string key, text;  // set: dotted key and value text
  Sender sender;          // where a status reply goes
  std::int64_t time_ns = 0;
};

class ControlSink {
 public:
  virtual ~ControlSink() = default;
  virtual void control(const ControlRequest& request) = 0;
  // A well-formed request from a sender outside control.allow, dropped (and counted in
  // rejected). For the operator's log; the default ignores it.
  virtual void control_rejected(const ControlRequest& request) { (void)request; }
};

enum class DatagramOutcome {
  decoded,    // parsed; its messages were handled or counted (unknown, rejected)
  malformed,  // failed validation or parsing
  oversized,  // larger than osc.max_datagram, not read
};

class OscInput {
 public:
  OscInput(const InputDef& def, const TrackerContext& context, SourceSink& sources,
           ControlSink& control);

  void configure(const InputDef& def, const TrackerContext& context);

  // Decodes one datagram received from `sender` at `arrival_ns` (sim-time ns).
  DatagramOutcome decode(const std::uint8_t* bytes, std::size_t size, const Sender& sender,
                         std::int64_t arrival_ns);
  // Ends silent sources (counters and leave events); call now and then.
  void expire(std::int64_t now_ns) { tracker_.expire(now_ns); }

  const OscCounters& counters() const { return counters_; }
  SourceCounters source_counters() const { return tracker_.counters(); }
  const SourceTracker& tracker() const { return tracker_; }
  // The Synapse joints whose streams the keep-alive must request.
  std::vector<std::string> synapse_joints_in_use() const;

 private:
  class Message;
  struct TuioFrame {
    std::string source;            // "source" name, part of the cursor identity
    std::vector<std::int32_t> alive;  // committed alive list
    std::vector<std::int32_t> pending_alive;
    bool alive_received = false;
    struct Set {
      std::int32_t id;
      float x, y;
    };
    std::vector<Set> sets;                                  // in first-seen order
    std::unordered_map<std::int32_t, std::size_t> set_index;  // cursor id -> its entry in sets
    std::vector<std::int32_t> sorted_alive;                 // scratch for commit_tuio
    std::int32_t fseq = 0;
    bool committed_once = false;
    std::int64_t last_ns = 0;
  };

  void handle_packet(const char* data, std::size_t size, const Sender& sender, std::int64_t t);
  void handle_message(const Message& m, const Sender& sender, std::int64_t t);
  bool handle_synapse(const Message& m, const Sender& sender, std::int64_t t);
  bool handle_osceleton(const Message& m, const Sender& sender, std::int64_t t);
  bool handle_tuio(const Message& m, const Sender& sender, std::int64_t t);
  bool handle_kinectv2(const Message& m, const Sender& sender, std::int64_t t);
  bool handle_curtain(const Message& m, const Sender& sender, std::int64_t t);
  void commit_tuio(TuioFrame& frame, const Sender& sender, std::int64_t t);
  bool uses_joint(Dialect d, std::string_view joint) const;
  void observe_joint(Dialect d, const Sender& sender, std::string_view user, std::string_view joint, float x, float y,
                     float depth_m, std::int64_t t);
  bool allowed(const std::vector<std::uint32_t>& list, std::uint32_t address) const;

  InputDef def_;
  TrackerContext context_;
  OscCounters counters_;
  SourceTracker tracker_;
  ControlSink& control_;
  std::vector<std::uint32_t> control_allow_;
  std::vector<std::uint32_t> input_allow_;
  std::map<std::uint64_t, TuioFrame> tuio_;  // per sender (address << 16 | port); bounded
};

}  // namespace curtain::input
