// TUIO 1.1 and 2.0, as mkalten's reference implementations send and read them
// (TUIO11_CPP TUIO/TuioServer.cpp and TuioClient.cpp, TUIO20_CPP TUIO2/TuioServer.cpp and
// TuioClient.cpp; docs/bridges.md has the details).
#include <algorithm>
#include <string>
#include <unordered_set>

#include "curtain/input/osc_decoder.hpp"

#include "osc_message.hpp"

namespace curtain::input {

namespace {

constexpr std::size_t kMaxEntries = 1024;   // sets, alive ids or components in one frame
constexpr std::size_t kMaxTuioFrames = 64;  // senders × profiles (or sources) tracked

// The profiles curtain reads, their index in the frame key, and where a `set` has x, y.
struct TuioProfile {
  std::string_view address;
  std::string_view name;      // the joint name in mapping.tuio.joints
  std::string_view set_form;  // "set", s_id, ... up to and including y (osc_message.hpp's letters)
  std::size_t x_arg;
};
constexpr std::array<TuioProfile, 3> kTuioProfiles = {{
    {"/tuio/2Dcur", "2Dcur", "sknn", 2},   // set s_id x y X Y m
    {"/tuio/2Dobj", "2Dobj", "skknn", 3},  // set s_id class_id x y a X Y A m r
    {"/tuio/2Dblb", "2Dblb", "sknn", 2},   // set s_id x y a w h f X Y A m r
}};

// What each message takes, for the refusal's log line. Session ids and frame numbers are
// whole numbers, coordinates any number; each of i, f, d or h.
constexpr std::string_view kFormProfile =
    "a command (source, alive, set, fseq) at /tuio/2Dcur, /tuio/2Dobj or /tuio/2Dblb";
constexpr std::string_view kFormSource = ",ss source <name>";
constexpr std::string_view kFormAlive = ",s alive, then session ids (whole numbers: i, f, d or h)";
constexpr std::string_view kFormSet =
    ",s set, session id (2Dobj: and class id), x y, then numbers (whole ids; all i, f, d or h)";
constexpr std::string_view kFormFseq = ",s fseq, then the frame number (whole: i, f, d or h)";
constexpr std::string_view kFormFrm = "the frame id first (a whole number up to 2^32 - 1)";
constexpr std::string_view kFormPtr = "s_id tu_id c_id x y, then numbers (whole ids; all i, f, d or h)";
constexpr std::string_view kFormBnd = "s_id x y, then numbers (a whole id; all i, f, d or h)";
constexpr std::string_view kFormAlv = "session ids (whole numbers: i, f, d or h)";
constexpr std::string_view kFormOther = "a session id (a whole number) first";

// TUIO 2.0 frame ids are 32-bit serial numbers (RFC 1982 arithmetic): `id` comes before
// `last` when it is 1 to 2^31 - 1 behind it, modulo 2^32. So an id that wraps past
// 0xFFFFFFFF to 1 is newer, and one exactly 2^31 away (RFC 1982 leaves it undefined) is
// taken as newer too, like a restart.
bool serial_before(std::uint32_t id, std::uint32_t last) {
  const std::uint32_t behind = last - id;  // modulo 2^32
  return behind != 0 && behind < 0x80000000u;
}

template <class Map>
void make_room(Map& frames) {
  if (frames.size() < kMaxTuioFrames) return;
  auto oldest = std::min_element(frames.begin(), frames.end(),
                                 [](const auto& a, const auto& b) { return a.second.last_ns < b.second.last_ns; });
  frames.erase(oldest);
}

}  // namespace

// ---- TUIO 1.1 -----------------------------------------------------------------------

bool OscDecoder::handle_tuio(const Message& m, const Sender& sender, std::int64_t t) {
  const auto profile = std::find_if(kTuioProfiles.begin(), kTuioProfiles.end(),
                                    [&](const TuioProfile& p) { return p.address == m.address; });
  // Other profiles (/tuio/25Dcur, /tuio/3Dobj, custom ones) are TUIO that curtain does
  // not read.
  if (profile == kTuioProfiles.end() || !m.fits_prefix("s")) return wrong_form(Dialect::tuio, m, sender, kFormProfile);
  const TuioKey key{std::uint64_t{sender.address} << 16 | sender.port,
                    static_cast<int>(profile - kTuioProfiles.begin())};
  auto it = tuio_.find(key);
  if (it == tuio_.end()) {
    make_room(tuio_);
    it = tuio_.emplace(key, TuioFrame{}).first;
  }
  TuioFrame& frame = it->second;
  frame.last_ns = t;
  const std::string_view command = m.args[0].s;
  if (command == "source") {
    if (!m.fits("ss")) return wrong_form(Dialect::tuio, m, sender, kFormSource);
    frame.source = std::string(m.args[1].s.substr(0, kMaxNameBytes));
    return true;
  }
  if (command == "alive") {
    if (!m.fits_then("s", 'k')) return wrong_form(Dialect::tuio, m, sender, kFormAlive);
    frame.pending_alive.clear();
    for (std::size_t k = 1; k < m.args.size(); ++k) frame.pending_alive.push_back(m.int32(k));
    frame.alive_received = true;
    return true;
  }
  if (command == "set") {
    // The velocities, angles and accelerations after x, y are not needed, but every one
    // must be a number.
    if (!m.fits_then(profile->set_form, 'n')) return wrong_form(Dialect::tuio, m, sender, kFormSet);
    TuioFrame::Set s{m.int32(1), m.real(profile->x_arg), m.real(profile->x_arg + 1)};
    // A later set of the same cursor in one frame replaces the earlier one in its place.
    if (auto same = frame.set_index.find(s.id); same != frame.set_index.end()) {
      frame.sets[same->second] = s;
    } else if (frame.sets.size() < kMaxEntries) {
      frame.set_index.emplace(s.id, frame.sets.size());
      frame.sets.push_back(s);
    } else {
      ++counters_.frame_overflow;
    }
    return true;
  }
  if (command == "fseq") {
    if (!m.fits("sk")) return wrong_form(Dialect::tuio, m, sender, kFormFseq);
    const std::int32_t fseq = m.int32(1);
    // TuioClient's rule. A positive fseq at or after the current frame commits: a frame
    // too big for one packet comes as several bundles with the same fseq, each with the
    // full alive list. One 1..100 behind the current frame arrived late and is dropped;
    // further behind, the server restarted. 0 and below (-1: the server's start, end and
    // full-state bundles) always commit and leave the current frame as it is.
    // (The difference in 64 bits: fseq is any int32 a sender likes, and 2^28 - (-2^31)
    // overflowed, as the decode fuzzer found.)
    const bool late = fseq > 0 && frame.committed_once && fseq < frame.fseq && std::int64_t{frame.fseq} - fseq <= 100;
    if (late) {
      ++counters_.late_frames;
      frame.sets.clear();
      frame.set_index.clear();
      frame.alive_received = false;
      return true;
    }
    commit_tuio(frame, profile->name, sender, t);
    if (fseq > 0) {
      frame.fseq = fseq;
      frame.committed_once = true;
    }
    return true;
  }
  return wrong_form(Dialect::tuio, m, sender, kFormProfile);
}

void OscDecoder::commit_tuio(TuioFrame& frame, std::string_view profile, const Sender& sender, std::int64_t t) {
  auto user_of = [&](std::int32_t id) {
    return frame.source.empty() ? std::to_string(id) : frame.source + "#" + std::to_string(id);
  };
  for (const TuioFrame::Set& s : frame.sets) {
    // The alive list decides when it ends, not its silence.
    observe_point(Dialect::tuio, sender, user_of(s.id), profile, s.x, s.y, std::nullopt, t, true);
  }
  if (frame.alive_received) {
    // No remove message in TUIO: a cursor is gone when its id leaves the alive list.
    // Sorted lookups keep this n log n: pairwise, a flood of 1,023-id lists would cost a
    // million comparisons a frame.
    frame.sorted_alive.assign(frame.pending_alive.begin(), frame.pending_alive.end());
    std::sort(frame.sorted_alive.begin(), frame.sorted_alive.end());
    for (std::int32_t id : frame.alive) {
      if (!std::binary_search(frame.sorted_alive.begin(), frame.sorted_alive.end(), id)) {
        tracker_.remove(Dialect::tuio, sender, user_of(id), profile, t);
      }
    }
    // A cursor the list names without a set is held still (TuioServer sends a set only for
    // what moved): it stays, as in TuioClient, which keeps a cursor until a list drops it.
    for (std::int32_t id : frame.pending_alive) {
      if (!frame.set_index.contains(id)) tracker_.hold(Dialect::tuio, sender, user_of(id), profile, t);
    }
    frame.alive.swap(frame.pending_alive);
  }
  frame.pending_alive.clear();
  frame.sets.clear();
  frame.set_index.clear();
  frame.alive_received = false;
}

// ---- TUIO 2.0 -----------------------------------------------------------------------

bool OscDecoder::handle_tuio2(const Message& m, const Sender& sender, std::int64_t t) {
  const std::uint64_t from = std::uint64_t{sender.address} << 16 | sender.port;
  if (m.address == "/tuio2/frm") {
    // frame id, time tag, dimension, source name (,itis); a frame split over bundles
    // repeats it with the same id.
    if (!m.fits_prefix("u")) return wrong_form(Dialect::tuio2, m, sender, kFormFrm);
    const std::string source = m.fits("utks") ? std::string(m.args[3].s.substr(0, kMaxNameBytes)) : std::string();
    const Tuio2Key key{from, source};
    auto it = tuio2_.find(key);
    if (it == tuio2_.end()) {
      make_room(tuio2_);
      it = tuio2_.emplace(key, Tuio2Frame{}).first;
    }
    // The components that follow belong to this source, until the next frm.
    Tuio2Frame& frame = it->second;
    frame.last_ns = t;
    frame.frm_order = ++tuio2_frms_;
    std::uint32_t id = 0;
    read_serial(m.args[0], id);
    // TuioClient's rule: late is an id before the last one that is not 0 (reserved) and
    // less than a second after the previous frame (else the server restarted); "before"
    // as serial numbers, so the wrap past 0xFFFFFFFF is not late (TuioClient compares
    // them as plain integers and drops every frame for a second after the wrap).
    frame.late = frame.started && id != 0 && serial_before(id, frame.frame) && t - frame.frame_ns < 1'000'000'000;
    if (frame.late) {
      ++counters_.late_frames;
      return true;
    }
    if (!frame.started || id != frame.frame) frame.pending.clear();
    frame.frame = id;
    frame.frame_ns = t;
    frame.started = true;
    return true;
  }
  // The components and the alive list belong to the source of the newest frm from this
  // sender.
  Tuio2Frame* frame = nullptr;
  const std::string* source = nullptr;
  for (auto& [k, f] : tuio2_) {
    if (k.first == from && (!frame || f.frm_order > frame->frm_order)) {
      frame = &f;
      source = &k.second;
    }
  }
  // A component or alive list before any frm of its sender has no frame to belong to:
  // counted in orphaned and dropped. One of a late frame goes with its frame (counted once,
  // in late_frames).
  auto framed = [&] {
    if (!frame) ++counters_.orphaned;
    return frame && !frame->late;
  };
  auto component = [&](std::string_view kind, std::string_view prefix, std::size_t x_arg, std::string_view form) {
    if (!m.fits_then(prefix, 'n')) return wrong_form(Dialect::tuio2, m, sender, form);
    if (!framed()) return true;
    if (frame->pending.size() < kMaxEntries) {
      frame->pending.push_back({m.int32(0), kind, m.real(x_arg), m.real(x_arg + 1)});
    } else {
      ++counters_.frame_overflow;
    }
    return true;
  };
  if (m.address == "/tuio2/ptr") return component("ptr", "kkknn", 3, kFormPtr);  // s_id tu_id c_id x y a s r p ...
  if (m.address == "/tuio2/tok") return component("tok", "kkknn", 3, kFormPtr);  // s_id tu_id c_id x y a ...
  if (m.address == "/tuio2/bnd") return component("bnd", "knn", 1, kFormBnd);    // s_id x y a w h f ...
  if (m.address == "/tuio2/alv") {
    if (!m.fits_then("", 'k')) return wrong_form(Dialect::tuio2, m, sender, kFormAlv);
    if (!framed()) return true;
    std::vector<std::pair<std::int32_t, std::string_view>> alive;
    std::vector<std::int32_t> ids;
    for (std::size_t k = 0; k < m.args.size(); ++k) ids.push_back(m.int32(k));
    std::sort(ids.begin(), ids.end());
    // Components in the alive list keep their kind from when they were last seen.
    for (const auto& entry : frame->alive) {
      if (std::binary_search(ids.begin(), ids.end(), entry.first)) {
        alive.push_back(entry);
      } else {
        tracker_.remove(Dialect::tuio2, sender, *source + "#" + std::to_string(entry.first), entry.second, t);
      }
    }
    commit_tuio2(*frame, ids, *source, sender, t);
    // Named without a component this frame: held still (see commit_tuio). One that had a
    // component was just observed, and hold() leaves it.
    for (const auto& [id, kind] : alive) {
      tracker_.hold(Dialect::tuio2, sender, *source + "#" + std::to_string(id), kind, t);
    }
    // A set of what is already in `alive`, so 1,024 components against 1,024 alive ids
    // cost a thousand lookups, not a million comparisons.
    auto code = [](std::int32_t id, std::string_view kind) {
      return static_cast<std::int64_t>(id) * 4 + (kind == "ptr" ? 0 : kind == "tok" ? 1 : 2);
    };
    std::unordered_set<std::int64_t> known;
    known.reserve(alive.size() + frame->pending.size());
    for (const auto& e : alive) known.insert(code(e.first, e.second));
    for (const auto& c : frame->pending) {
      if (!std::binary_search(ids.begin(), ids.end(), c.id)) continue;
      if (!known.insert(code(c.id, c.kind)).second) continue;
      if (alive.size() < kMaxEntries) {
        alive.emplace_back(c.id, c.kind);
      } else {
        ++counters_.frame_overflow;  // not followed: it ends by its timeout, not by alv
      }
    }
    frame->alive.swap(alive);
    frame->pending.clear();
    return true;
  }
  // /tuio2/sym, chg, ocg, icg, skg, s3d, ...: TUIO 2.0 that curtain does not read.
  return m.fits_prefix("k") ? true : wrong_form(Dialect::tuio2, m, sender, kFormOther);
}

void OscDecoder::commit_tuio2(Tuio2Frame& frame, const std::vector<std::int32_t>& sorted_alive,
                              const std::string& source, const Sender& sender, std::int64_t t) {
  for (const Tuio2Frame::Component& c : frame.pending) {
    // A component the frame's own alive list leaves out is not there.
    if (!std::binary_search(sorted_alive.begin(), sorted_alive.end(), c.id)) continue;
    observe_point(Dialect::tuio2, sender, source + "#" + std::to_string(c.id), c.kind, c.x, c.y, std::nullopt, t, true);
  }
}

}  // namespace curtain::input
