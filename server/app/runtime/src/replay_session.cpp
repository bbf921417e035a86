#include "curtain/app/replay_session.hpp"

namespace curtain::app {

ReplaySession::ReplaySession(const config::Config& config, util::Logger& log)
    : runtime_(config, log, RuntimeHooks{}, std::string{}, Runtime::Mode::replay) {}

std::unique_ptr<ReplaySession> ReplaySession::open(const std::string& path, const config::Config& config,
                                                   util::Logger& log, std::string& error, const ReplayPorts& ports) {
  std::unique_ptr<ReplaySession> s(new ReplaySession(config, log));
  s->packets_ = RecordedPackets::open(path, config, log, error, ports);
  if (!s->packets_ || !s->packets_->start(*s, error)) return nullptr;
  return s;
}

void ReplaySession::packet(const Packet& p) { runtime_.handoff().decode(p.data, p.size, p.from, p.stamp_ns); }

void ReplaySession::tick(std::int64_t now_ns) { runtime_.handoff().expire(now_ns); }

void ReplaySession::substep() {
  packets_->deliver_until(runtime_.sim().time_ns());
  runtime_.substep();
}

}  // namespace curtain::app
