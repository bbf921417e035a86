#include "curtain/app/startup.hpp"

#include <chrono>

#include "curtain/config/load.hpp"

namespace curtain::app {

void log_tuned_file(const config::LoadResult& loaded, util::Logger& log) {
  if (loaded.tuned_path.empty()) return;
  for (const auto& e : loaded.tuned_errors) log.warn("tuned values left out: " + e.str());
  if (!loaded.tuned_errors.empty()) return;
  std::size_t keys = 0;
  for (const auto& [key, where] : loaded.set_at) {
    if (where.compare(0, loaded.tuned_path.size() + 1, loaded.tuned_path + ":") == 0) ++keys;
  }
  if (keys > 0) log.info("tuned values: " + std::to_string(keys) + " key(s) from " + loaded.tuned_path);
}

std::optional<config::Config> load_config(const std::string& path, const std::vector<std::string>& sets,
                                          util::Logger& log, std::vector<render::DecodedImage>* images) {
  config::LoadResult loaded = config::load(path, sets, config::ImageCheck::decode);
  if (!loaded.ok()) {
    for (const auto& e : loaded.errors) log.error(e.str());
    return std::nullopt;
  }
  log.set_level(util::parse_log_level(loaded.config.log.level));
  log_tuned_file(loaded, log);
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
