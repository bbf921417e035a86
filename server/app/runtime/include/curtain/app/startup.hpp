// What the commands that load a config and listen for OSC (run, monitor, calibrate) do
// the same way: read the config (its errors logged, its log level applied), build the
// tracker's context, read the steady clock, and give the listener a log line sink.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "curtain/config/config.hpp"
#include "curtain/input/source_tracker.hpp"
#include "curtain/render/image_file.hpp"
#include "curtain/util/logger.hpp"

namespace curtain::app {

// The file plus its --set overrides, its images decoded (config::ImageCheck::decode);
// nullopt after logging every error (exit 2). `images`, when given, gets the decoded
// images for the window (open_frontend), so they are not read a second time.
std::optional<config::Config> load_config(const std::string& path, const std::vector<std::string>& sets,
                                          util::Logger& log, std::vector<render::DecodedImage>* images = nullptr);

// What the tracker takes from outside the input section: the world it maps into, the
// force it scales, and the sim's timeout, so its counters agree with what the cloth saw.
input::TrackerContext tracker_context(const config::Config& config);

// std::chrono::steady_clock, ns.
std::int64_t steady_ns();

// The UdpListener's log callback into `log`.
std::function<void(util::LogLevel, const std::string&)> listener_log(util::Logger& log);

}  // namespace curtain::app
