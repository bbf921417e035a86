// The one decode entry for OSC datagrams, live or replayed: decode(bytes, size, sender,
// arrival). Bytes are validated (osc_scan.hpp), parsed with oscpack behind a guard that
// catches every osc::Exception, and dispatched by address shape and type tags to the
// dialect adapters (docs/bridges.md, "What curtain reads of each bridge", has every form):
//
//   Synapse            /<joint>_pos_screen ,fff, /tracking_skeleton ,i
//   OSCeleton          /joint ,sifff | ,sff (-k); /joint/<name>/<id> ,fff|,ff (-q);
//                      /new_user, /new_skel, /lost_user ,i or none (-n); /user/<id>, /orient
//   nuitrack           /joint ,isfff
//   OSCeleton-SDK2     /osceleton2/joint ,siiffffd, /osceleton2/hand ,iiiffffifd
//   KinectV2-OSC       /bodies/<id>/joints/<Name> ,fff[s]
//   Azure Kinect       /bodies/<i>/joints/<0..31> ,fff | ,fffffff
//   TUIO 1.1           /tuio/2Dcur|2Dobj|2Dblb source|alive|set|fseq, committed on fseq
//   TUIO 2.0           /tuio2/frm, ptr, tok, bnd, alv (committed on alv)
//   mediapipe-osc      /mediapipe/pose ,i + 33 × ffff, /mediapipe/hands ,i + n × 21 × ffff
//   ofxSynapse         /joint ,sff (camel-case names), /joint ,sfff
//   Kinect2OSC         /count ,i, /centroid/<i> ,ff, /blob/<i>, /flow/
//   NI mate            /<Joint_Name>[_<user>] ,fff | 7 | 12 floats, /NI_mate_sync
//   [custom.<name>]    what the config declares (tried first; a matching address in
//                      another form passes on to the built-in dialects)
//   generic            /curtain/pointer ,sff[i] id x y [action]
//   control            /curtain/reset, /curtain/gravity ,i, /curtain/status [,i port],
//                      /curtain/set ,s key value
//
// The tags above are what the bridges send; wherever a number is read, any of i, f, d and
// h is taken, and T or F for an on/off value (src/osc_message.hpp has the rule).
// A message whose address belongs to a dialect but whose form does not is counted in
// unknown and unknown_by_dialect (a /curtain/ address: unknown_control), and reported to
// the sink with the form that address takes.
// No socket, clock or thread here; the caller serialises calls.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include <optional>
#include <utility>

#include "curtain/input/counters.hpp"
#include "curtain/input/input_def.hpp"
#include "curtain/input/source_tracker.hpp"

namespace curtain::input {

// One parsed message as plain values (src/osc_message.hpp, private to the decoder).
struct OscMessageView;

struct ControlRequest {
  // quality: "/curtain/quality ,i level" or ",is level why", a level of sim.ladder. curtain
  // records its own level changes as this message, with why, so a replay makes them too.
  enum class Kind { reset, gravity, status, set, quality };
  Kind kind = Kind::status;
  int value = 0;  // gravity: 0 off, otherwise on; quality: the level
  // status: the port the request asked the reply to go to (at the sender's own address);
  // 0 when it named none.
  std::uint16_t reply_port = 0;
  std::string key, text;  // set: dotted key, and the value as a config file's text; quality: the why
  // set: the key was over kMaxSetKeyBytes or the value over kMaxSetValueBytes. Neither is
  // kept (a cut value could still be a valid, different one); the setting is refused.
  bool too_long = false;
  static constexpr std::size_t kMaxSetKeyBytes = 128, kMaxSetValueBytes = 1024;
  Sender sender;  // where a status reply goes
  std::int64_t time_ns = 0;
};
// The OSC address a request of `kind` arrives on ("/curtain/reset" …), static text.
const char* control_address(ControlRequest::Kind kind);

// A well-formed message curtain did not use: no dialect's address, or a dialect's
// address in a form that dialect does not send.
struct UnrecognisedMessage {
  std::optional<Dialect> dialect;  // whose address shape it has, if any
  std::string_view address;
  std::string_view tags;
  Sender sender;
  // A /curtain/ control address (reset, gravity, status, set, or none of them) in a form
  // curtain does not read; counted in unknown_control.
  bool control = false;
  // The form the address takes, when it is a dialect's or curtain's (static text).
  std::string_view form;
  std::int64_t time_ns = 0;  // run time of its datagram
};
// The counter such a message went to, as the state file names it: "osc.unknown",
// "osc.unknown_by_dialect.<dialect>" or "osc.unknown_by_dialect.control".
std::string counter_name(const UnrecognisedMessage& message);

class ControlSink {
 public:
  virtual ~ControlSink() = default;
  virtual void control(const ControlRequest& request) = 0;
  // A well-formed request from a sender outside control.allow, dropped (and counted in
  // rejected). For the operator's log; the default ignores it.
  virtual void control_rejected(const ControlRequest& request) { (void)request; }
  // A message counted in unknown, for the log; the default ignores it.
  virtual void unrecognised(const UnrecognisedMessage& message) { (void)message; }
  // A message from a sender outside input.allow, dropped (and counted in rejected); the
  // default ignores it.
  virtual void not_allowed(const UnrecognisedMessage& message) { (void)message; }
};

enum class DatagramOutcome {
  decoded,    // parsed; its messages were handled or counted (unknown, rejected)
  malformed,  // failed validation or parsing
  oversized,  // larger than osc.max_datagram, not read
};

class OscDecoder {
 public:
  OscDecoder(const InputDef& def, const TrackerContext& context, SourceSink& sources, ControlSink& control);

  void configure(const InputDef& def, const TrackerContext& context);

  // Decodes one datagram received from `sender` at `arrival_ns` (sim-time ns).
  DatagramOutcome decode(const std::uint8_t* bytes, std::size_t size, const Sender& sender, std::int64_t arrival_ns);
  // Ends silent sources (counters and leave events); call now and then.
  void expire(std::int64_t now_ns) { tracker_.expire(now_ns); }

  const OscCounters& counters() const { return counters_; }
  SourceCounters source_counters() const { return tracker_.counters(); }
  const SourceTracker& tracker() const { return tracker_; }
  // Told about every observation the tracker makes (nullptr: none).
  void set_listener(ObservationListener* listener) { tracker_.set_listener(listener); }
  // The Synapse joints whose streams the keep-alive must request.
  std::vector<std::string> synapse_joints_in_use() const;

 private:
  using Message = OscMessageView;
  // One TUIO 1.1 profile's frame from one sender: set messages are collected until fseq.
  struct TuioFrame {
    std::string source;               // "source" name, part of the cursor identity
    std::vector<std::int32_t> alive;  // committed alive list
    std::vector<std::int32_t> pending_alive;
    bool alive_received = false;
    struct Set {
      std::int32_t id;
      float x, y;
    };
    std::vector<Set> sets;                                    // in first-seen order
    std::unordered_map<std::int32_t, std::size_t> set_index;  // cursor id -> its entry in sets
    std::vector<std::int32_t> sorted_alive;                   // scratch for commit_tuio
    std::int32_t fseq = 0;
    bool committed_once = false;
    std::int64_t last_ns = 0;
  };
  // One TUIO 2.0 source's frame: components are collected from /tuio2/frm to /tuio2/alv
  // (a frame split over several bundles repeats frm with the same id; only the last has alv).
  struct Tuio2Frame {
    struct Component {
      std::int32_t id;
      std::string_view kind;  // "ptr", "tok" or "bnd" (static strings)
      float x, y;
    };
    std::vector<Component> pending;
    std::vector<std::pair<std::int32_t, std::string_view>> alive;  // committed (id, kind)
    std::uint32_t frame = 0;
    bool late = false;
    bool started = false;
    std::int64_t frame_ns = 0;
    std::int64_t last_ns = 0;     // of its newest frm, for eviction
    std::uint64_t frm_order = 0;  // which source's frm from a sender came last
  };
  using TuioKey = std::pair<std::uint64_t, int>;           // sender, profile
  using Tuio2Key = std::pair<std::uint64_t, std::string>;  // sender, source name

  void handle_packet(const char* data, std::size_t size, const Sender& sender, std::int64_t t);
  void handle_message(const Message& m, const Sender& sender, std::int64_t t);
  bool handle_synapse(const Message& m, const Sender& sender, std::int64_t t);
  bool handle_joint(const Message& m, const Sender& sender, std::int64_t t);
  bool handle_osceleton(const Message& m, const Sender& sender, std::int64_t t);
  bool handle_osceleton2(const Message& m, const Sender& sender, std::int64_t t);
  bool handle_bodies(const Message& m, const Sender& sender, std::int64_t t);
  bool handle_tuio(const Message& m, const Sender& sender, std::int64_t t);
  bool handle_tuio2(const Message& m, const Sender& sender, std::int64_t t);
  bool handle_mediapipe(const Message& m, const Sender& sender, std::int64_t t);
  void index_mediapipe_joints();
  bool handle_kinect2osc(const Message& m, const Sender& sender, std::int64_t t);
  bool handle_nimate(const Message& m, const Sender& sender, std::int64_t t);
  bool handle_custom(const Message& m, const Sender& sender, std::int64_t t, bool& wrong_form_seen);
  bool handle_curtain(const Message& m, const Sender& sender, std::int64_t t);
  void commit_tuio(TuioFrame& frame, std::string_view profile, const Sender& sender, std::int64_t t);
  void commit_tuio2(Tuio2Frame& frame, const std::vector<std::int32_t>& sorted_alive, const std::string& source,
                    const Sender& sender, std::int64_t t);
  // Counts a message with `d`'s address shape but not its form, and reports it; true, so
  // the caller can return it as claimed.
  bool wrong_form(Dialect d, const Message& m, const Sender& sender, std::string_view form);
  // The same for a /curtain/ control address (counted in unknown_control).
  bool wrong_control_form(const Message& m, const Sender& sender, std::string_view form);
  bool uses_joint(Dialect d, std::string_view joint) const;
  void observe_point(Dialect d, const Sender& sender, std::string_view user, std::string_view joint, float x, float y,
                     std::optional<Depth> depth, std::int64_t t, bool held = false);
  // OSCeleton's x, y (normalised or -xr mm) to its normalised form and depth in metres.
  // Returns the unit z was sent in: "mm" (-xr) or "normalised".
  const char* osceleton_point(float& x, float& y, float& z_m, bool has_z) const;
  bool allowed(const std::vector<std::uint32_t>& list, std::uint32_t address) const;

  InputDef def_;
  TrackerContext context_;
  OscCounters counters_;
  std::int64_t message_ns_ = 0;   // the run time of the message being handled
  std::string custom_form_text_;  // the form of the custom table a message's address matched
  SourceTracker tracker_;
  ControlSink& control_;
  std::vector<std::uint32_t> control_allow_;
  std::vector<std::uint32_t> input_allow_;
  std::map<TuioKey, TuioFrame> tuio_;     // bounded: kMaxTuioFrames
  std::map<Tuio2Key, Tuio2Frame> tuio2_;  // bounded the same way
  std::uint64_t tuio2_frms_ = 0;          // frm messages seen, to order them
  // Per sender (at most 64): the blob indices seen and not yet ended by a /count, so a
  // /count costs what it ends, not input.max_sources.
  std::map<std::uint64_t, std::set<std::int32_t>> kinect2osc_blobs_;
  std::vector<std::array<float, 3>> custom_points_;  // scratch: one message's points (x, y, z)
  // mapping.mediapipe.joints that are pose / hand landmarks, with their landmark index
  // (found once per configure, not per message).
  std::vector<std::pair<std::string_view, std::size_t>> mediapipe_pose_joints_, mediapipe_hand_joints_;
};

}  // namespace curtain::input
