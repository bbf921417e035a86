#include "curtain/app/quality_controller.hpp"

#include <algorithm>
#include <cmath>

namespace curtain::app {

namespace {
constexpr int kDwellDoublingsAtMost = 6;  // 64 dwells: a level that never fits is still retried
constexpr int kHoldsToForgive = 4;        // dwells a level holds before the dwell is back to its base

// Cost per sim ns of a level before it was measured: K passes and about one pass more
// (integration, pointers, tears) per substep of h.
double modelled_cost(const config::QualityLevel& level) {
  return (level.iterations + 1.0) / static_cast<double>(level.timestep_ns);
}
}  // namespace

QualityController::QualityController(std::vector<config::QualityLevel> ladder, double budget, double dwell_s,
                                     int max_substeps)
    : ladder_(std::move(ladder)),
      budget_(budget),
      base_dwell_ns_(static_cast<std::int64_t>(std::llround(dwell_s * 1e9))),
      dwell_ns_(base_dwell_ns_),
      max_substeps_(max_substeps),
      measured_(ladder_.size(), 0.0) {}

void QualityController::substep_ran(std::int64_t cost_ns) {
  const std::int64_t h = ladder_[static_cast<std::size_t>(level_)].timestep_ns;
  at_level_ns_ += h;
  window_sim_ns_ += h;
  window_cost_ns_ += cost_ns;
  frame_sim_ns_ += h;
  frame_cost_ns_ += cost_ns;
  if (window_sim_ns_ >= kWindowNs) {
    load_ = static_cast<double>(window_cost_ns_) / static_cast<double>(window_sim_ns_);
    measured_[static_cast<std::size_t>(level_)] = load_;
    window_full_ = true;
    window_sim_ns_ = 0;
    window_cost_ns_ = 0;
  }
  if (at_level_ns_ >= kHoldsToForgive * dwell_ns_) {
    dwell_ns_ = base_dwell_ns_;
    stepped_up_ = false;
  }
}

double QualityController::relative_cost(int of, int to) const {
  const double measured_of = measured_[static_cast<std::size_t>(of)],
               measured_to = measured_[static_cast<std::size_t>(to)];
  if (measured_of > 0 && measured_to > 0) return measured_of / measured_to;
  return modelled_cost(ladder_[static_cast<std::size_t>(of)]) / modelled_cost(ladder_[static_cast<std::size_t>(to)]);
}

std::optional<QualityChange> QualityController::frame(int due) {
  const int last = static_cast<int>(ladder_.size()) - 1;
  const bool has_load = window_full_;
  // The load of this frame's substeps: a backlog they did not cause (the host stalled the
  // process, a slow frame) is caught up by running them, not by stepping down.
  const double frame_load =
      frame_sim_ns_ > 0 ? static_cast<double>(frame_cost_ns_) / static_cast<double>(frame_sim_ns_) : 0.0;
  frame_sim_ns_ = 0;
  frame_cost_ns_ = 0;
  if (level_ < last) {
    // Half the cap: with the cap at 1 or 2 any owed substep beyond the first counts.
    const int backlog = std::max(2, (max_substeps_ + 1) / 2);
    // The backlog left by the level before drains at this one: it counts again once it
    // has, or the next level down would be taken for the same overload.
    if (due < backlog) backlog_drained_ = true;
    if (due >= backlog && backlog_drained_ && frame_load > budget_) {
      return QualityChange{level_, level_ + 1, frame_load, QualityChange::Why::backlog};
    }
    if (has_load && load_ > budget_) return QualityChange{level_, level_ + 1, load_, QualityChange::Why::over_budget};
  }
  if (level_ > 0 && has_load && at_level_ns_ >= dwell_ns_) {
    const double predicted = load_ * relative_cost(level_ - 1, level_);
    if (predicted <= kUpMargin * budget_) return QualityChange{level_, level_ - 1, load_, QualityChange::Why::fits};
  }
  return std::nullopt;
}

void QualityController::changed(int level) {
  level = std::clamp(level, 0, static_cast<int>(ladder_.size()) - 1);
  if (level == level_) return;
  // A step up taken back before it held for a dwell: the level above does not fit yet.
  if (level > level_ && stepped_up_ && at_level_ns_ < dwell_ns_) {
    dwell_ns_ = std::min(dwell_ns_ * 2, base_dwell_ns_ << kDwellDoublingsAtMost);
  }
  stepped_up_ = level < level_;
  level_ = level;
  at_level_ns_ = 0;
  window_sim_ns_ = 0;
  window_cost_ns_ = 0;
  load_ = 0.0;
  window_full_ = false;
  backlog_drained_ = false;
}

}  // namespace curtain::app
