// The [custom.<name>] mappings: bridges curtain does not know, declared in the config.
#include <algorithm>
#include <array>
#include <string>

#include "curtain/input/osc_decoder.hpp"

#include "osc_message.hpp"

namespace curtain::input {

namespace {

// What an address pattern's "{id}" and "{joint}" parts captured.
struct Captures {
  std::string_view id, joint;
};

// `pattern` parts: a literal, "*" (any one part), "{id}" or "{joint}" (any one part,
// captured). Both strings start with '/'; every part must match, none may be left over.
bool match_address(std::string_view pattern, std::string_view address, Captures& captures) {
  captures = {};
  if (pattern.empty() || address.empty()) return false;
  std::size_t p = 1, a = 1;
  while (true) {
    const std::size_t p_end = std::min(pattern.find('/', p), pattern.size());
    const std::size_t a_end = std::min(address.find('/', a), address.size());
    const std::string_view want = pattern.substr(p, p_end - p);
    const std::string_view part = address.substr(a, a_end - a);
    if (want == "{id}") {
      captures.id = part;
    } else if (want == "{joint}") {
      captures.joint = part;
    } else if (want != "*" && want != part) {
      return false;
    }
    if (want != part && part.empty()) return false;  // a wildcard takes one non-empty part
    const bool pattern_done = p_end == pattern.size(), address_done = a_end == address.size();
    if (pattern_done || address_done) return pattern_done && address_done;
    p = p_end + 1;
    a = a_end + 1;
  }
}

// An argument as text, for an id or joint taken from the arguments.
bool arg_text(const OscArg& arg, std::string& out) {
  if (arg.tag == 's' || arg.tag == 'S') {
    out = std::string(arg.s.substr(0, kMaxNameBytes));
    return true;
  }
  if (arg.tag == 'i') {
    out = std::to_string(arg.i);
    return true;
  }
  return false;
}

}  // namespace

bool OscDecoder::handle_custom(const Message& m, const Sender& sender, std::int64_t t, bool& wrong_form_seen) {
  // A table whose address matches but whose form does not passes the message on (to the
  // next table, then to the built-in dialects): a broad pattern such as "/{id}" must not
  // take another bridge's messages. The caller counts it as this dialect's wrong form
  // only if nothing else claims it.
  for (std::size_t index = 0; index < def_.custom.size(); ++index) {
    const CustomMappingDef& c = def_.custom[index];
    const auto custom = static_cast<std::int16_t>(index);
    Captures captures;
    if (!c.end_address.empty() && match_address(c.end_address, m.address, captures)) {
      std::string user(captures.id.substr(0, kMaxNameBytes));
      if (c.end_id_arg < 0 || (static_cast<std::size_t>(c.end_id_arg) < m.args.size() &&
                               arg_text(m.args[static_cast<std::size_t>(c.end_id_arg)], user))) {
        tracker_.remove_user(Dialect::custom, sender, user, t, custom);
        return true;
      }
      wrong_form_seen = true;
    }
    for (const std::string& ignored : c.ignore_addresses) {
      if (match_address(ignored, m.address, captures)) return true;
    }
    if (!match_address(c.address, m.address, captures)) continue;
    if (!c.types.empty() && m.tags != c.types) {
      wrong_form_seen = true;
      continue;
    }
    std::string user(captures.id.substr(0, kMaxNameBytes));
    std::string joint(captures.joint.substr(0, kMaxNameBytes));
    auto arg = [&](int i) -> const OscArg* {
      return i >= 0 && static_cast<std::size_t>(i) < m.args.size() ? &m.args[static_cast<std::size_t>(i)] : nullptr;
    };
    const bool named = (c.id_arg < 0 || (arg(c.id_arg) && arg_text(*arg(c.id_arg), user))) &&
                       (c.joint_arg < 0 || (arg(c.joint_arg) && arg_text(*arg(c.joint_arg), joint)));
    // Every point's coordinates must be there and be numbers before any is used.
    custom_points_.clear();
    bool numbers = named;
    for (int k = 0; numbers && k < c.points; ++k) {
      const int base = k * c.stride;
      std::array<float, 3> p{};
      const OscArg* ax = arg(c.x_arg + base);
      const OscArg* ay = arg(c.y_arg + base);
      const OscArg* az = c.z_arg >= 0 ? arg(c.z_arg + base) : nullptr;
      numbers = ax && ay && ax->number(p[0]) && ay->number(p[1]) && (c.z_arg < 0 || (az && az->number(p[2])));
      custom_points_.push_back(p);
    }
    if (!numbers) {
      wrong_form_seen = true;
      continue;
    }
    const auto& joints = c.mapping.joints;
    for (std::size_t k = 0; k < custom_points_.size(); ++k) {
      std::string name = joint;
      if (c.points > 1) name = k < c.point_names.size() ? c.point_names[k] : std::to_string(k);
      if (!joints.empty() && std::find(joints.begin(), joints.end(), name) == joints.end()) continue;
      Observation o;
      o.dialect = Dialect::custom;
      o.custom = custom;
      o.sender = sender;
      o.user = user;
      o.joint = name;
      o.x = custom_points_[k][0];
      o.y = custom_points_[k][1];
      o.z = custom_points_[k][2] * c.z_to_m;
      o.has_depth = c.z_arg >= 0;
      o.z_sent = custom_points_[k][2];
      o.z_unit = "the bridge's";
      o.time_ns = t;
      tracker_.observe(o);
    }
    return true;
  }
  return false;
}

}  // namespace curtain::input
