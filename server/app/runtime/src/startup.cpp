#include "curtain/app/startup.hpp"

#include <chrono>

#include "curtain/config/load.hpp"

namespace curtain::app {

std::optional<config::Config> load_config(const std::string& path, const std::vector<std::string>& sets,
                                          util::Logger& log, std::vector<render::DecodedImage>* images) {
  config::LoadResult loaded = config::load(path, sets, config::ImageCheck::decode);
  if (!loaded.ok()) {
    for (const auto& e : loaded.errors) log.error(e.str());
    return std::nullopt;
  }
  log.set_level(util::parse_log_level(loaded.config.log.level));
  if (images) *images = std::move(loaded.images);
  return std::move(loaded.config);
}

input::TrackerContext tracker_context(const config::Config& c) {
  return input::TrackerContext{c.sim.world.width, c.sim.world.height, c.sim.pointer.force_scale,
                               c.sim.pointer.timeout_ns};
}

std::int64_t steady_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

std::function<void(util::LogLevel, const std::string&)> listener_log(util::Logger& log) {
  return [&log](util::LogLevel level, const std::string& line) { log.write(level, line); };
}

}  // namespace curtain::app
