// The rules of sim.quality = "adaptive": which level of sim.ladder to run at, from the
// measured cost of the substeps. No clock: the caller says what each substep cost and how
// many substeps a frame owed, so a cost trace gives the same decisions every time (the
// tests drive it with synthetic traces). docs/configuration.md, Adaptive quality.
//
//   - load: the wall time the substeps took per second of sim time they simulated, over
//     the last kWindowNs of sim time at the current level (1.0: they only just keep up);
//   - down one level when a full window's load is above the budget, or at once when a
//     frame owes half of sim.max_substeps and its substeps' load is over the budget too
//     (the backlog is growing toward the cap, where time would be dropped, and the
//     substeps are why; a stall of the host is caught up by running them). After a
//     change only once the backlog has drained, so one overload steps down one level and
//     the window's load decides whether it was enough;
//   - up one level when the level above is predicted to need at most kUpMargin of the
//     budget and the current level has run for the dwell; the dwell doubles after a step
//     up that had to be taken back within a dwell, and returns to sim.quality_dwell_s
//     after a level holds for four dwells.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "curtain/config/config.hpp"

namespace curtain::app {

struct QualityChange {
  int from = 0;
  int to = 0;
  double load = 0.0;  // the measured load that caused it (0 for a forced change)
  enum class Why { over_budget, backlog, fits } why = Why::fits;
};

class QualityController {
 public:
  static constexpr std::int64_t kWindowNs = 500'000'000;  // sim time a load is measured over
  static constexpr double kUpMargin = 0.6;                // of the budget, for a step up

  QualityController(std::vector<config::QualityLevel> ladder, double budget, double dwell_s, int max_substeps);

  // One substep at the current level took `cost_ns` of wall time.
  void substep_ran(std::int64_t cost_ns);
  // After substeps of a frame that owed `due` (the fixed-step clock's count; the live
  // loop asks after each one). Returns the level to change to, if any; the caller
  // applies it at the next substep boundary and reports it back through `changed`.
  std::optional<QualityChange> frame(int due);
  // The level is now `level` (a decision applied, a forced one, a reload): the window
  // restarts there.
  void changed(int level);
  void set_max_substeps(int max_substeps) { max_substeps_ = max_substeps; }

  int level() const { return level_; }
  // The last full window's load at the current level (0 before one since the change).
  double load() const { return load_; }
  std::int64_t dwell_ns() const { return dwell_ns_; }

 private:
  // Cost per sim ns of a level relative to another, as measured, or from K/h before.
  double relative_cost(int of, int to) const;

  std::vector<config::QualityLevel> ladder_;
  double budget_;
  std::int64_t base_dwell_ns_;
  std::int64_t dwell_ns_;
  int max_substeps_;
  int level_ = 0;
  std::int64_t at_level_ns_ = 0;  // sim time run at the current level
  std::int64_t window_sim_ns_ = 0;
  std::int64_t window_cost_ns_ = 0;
  std::int64_t frame_sim_ns_ = 0;  // the substeps since the last frame()
  std::int64_t frame_cost_ns_ = 0;
  double load_ = 0.0;
  bool window_full_ = false;      // load_ is of a full window at this level
  bool backlog_drained_ = true;   // a frame at this level owed less than the backlog rule's count
  bool stepped_up_ = false;       // the current level was reached by a step up
  std::vector<double> measured_;  // load per level when it last ran a full window, 0 unknown
};

}  // namespace curtain::app
