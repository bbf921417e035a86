#include "curtain/app/refusal_log.hpp"

#include <utility>

#include "curtain/input/net_address.hpp"
#include "curtain/util/printable.hpp"

namespace curtain::app {

namespace {

constexpr std::size_t kAddressShown = 128, kTagsShown = 64;

std::string sender_text(const input::Sender& s) { return input::format_ipv4(s.address) + ":" + std::to_string(s.port); }

std::string arrived(const input::UnrecognisedMessage& m) {
  return util::printable(m.address.substr(0, kAddressShown)) + " ," + util::printable(m.tags.substr(0, kTagsShown));
}

}  // namespace

std::string RefusalLog::describe(const input::UnrecognisedMessage& m) {
  const std::string address = util::printable(m.address.substr(0, kAddressShown));
  std::string line = "refused " + arrived(m) + " from " + sender_text(m.sender) + ": ";
  line += m.form.empty() ? "no dialect reads " + address : address + " takes " + std::string(m.form);
  line += "; counted in " + input::counter_name(m);
  return line;
}

RefusalLog::SenderCount& RefusalLog::sender_count(const input::Sender& sender, std::int64_t t) {
  const std::uint64_t key = std::uint64_t{sender.address} << 16 | sender.port;
  if (auto it = senders_.find(key); it != senders_.end()) return it->second;
  if (senders_.size() >= kMaxSenders) return others_;
  SenderCount& c = senders_[key];
  c.line_ns = t;
  return c;
}

void RefusalLog::refused(const input::UnrecognisedMessage& m) {
  SenderCount& count = sender_count(m.sender, m.time_ns);
  std::string form = sender_text(m.sender) + " " + arrived(m);
  if (forms_.size() < kMaxForms && forms_.insert(std::move(form)).second) {
    lines_.push_back(describe(m) +
                     " (each form from each sender is logged once, then at most one line a minute per "
                     "sender)");
    count.line_ns = m.time_ns;
    return;
  }
  if (forms_.size() >= kMaxForms && !forms_full_said_ && !forms_.contains(form)) {
    forms_full_said_ = true;
    lines_.push_back("refused messages: " + std::to_string(kMaxForms) +
                     " different forms seen; new ones are counted and summed up once a minute per sender, not "
                     "logged one by one");
  }
  ++count.since;
  count.last = arrived(m) + " (" + input::counter_name(m) + ")";
}

std::vector<std::string> RefusalLog::take(std::int64_t now_ns, bool flush) {
  auto summary = [&](SenderCount& c, const std::string& who) {
    if (c.since == 0 || (!flush && now_ns - c.line_ns < kSummaryEveryNs)) return;
    lines_.push_back("refused " + std::to_string(c.since) + " more message(s) from " + who +
                     " since its last such line; the newest: " + c.last + " (at most one such line a minute)");
    c.since = 0;
    c.line_ns = now_ns;
  };
  for (auto& [key, c] : senders_) {
    summary(c, input::format_ipv4(static_cast<std::uint32_t>(key >> 16)) + ":" + std::to_string(key & 0xffff));
  }
  summary(others_, "other senders (more than " + std::to_string(kMaxSenders) + ")");
  return std::exchange(lines_, {});
}

}  // namespace curtain::app
