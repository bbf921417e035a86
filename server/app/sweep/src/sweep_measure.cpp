#include "curtain/app/sweep_measure.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <ctime>
#include <limits>
#include <stdexcept>

#include "curtain/sim/metrics.hpp"

namespace curtain::app {

namespace {

// Appends every particle's position in logical row-major order to `xy`.
void logical_positions(const sim::Cloth& cloth, std::vector<double>& xy) {
  xy.clear();
  for (int r = 0; r < cloth.rows(); ++r) {
    for (int c = 0; c < cloth.columns(); ++c) {
      const std::size_t i = cloth.slot(r, c);
      xy.push_back(cloth.x[i]);
      xy.push_back(cloth.y[i]);
    }
  }
}

// Strain and finiteness over the sample times, shared by the reference and the runs.
class StrainTally {
 public:
  void add(const sim::Cloth& state, std::span<const double> xy) {
    const sim::ClothMetrics m = sim::measure(state);
    max_strain_ = std::max(max_strain_, m.max_strain);
    sum_squares_ += m.rms_strain * m.rms_strain;
    ++samples_;
    finite_ = finite_ && m.finite && std::all_of(xy.begin(), xy.end(), [](double v) { return std::isfinite(v); });
  }
  void write(RunAccuracy& out) const {
    out.max_strain = max_strain_;
    out.rms_strain = samples_ > 0 ? std::sqrt(sum_squares_ / static_cast<double>(samples_)) : 0.0;
    out.finite = finite_;
  }

 private:
  double max_strain_ = 0.0;
  double sum_squares_ = 0.0;
  std::size_t samples_ = 0;
  bool finite_ = true;
};

std::uint64_t torn_count(const std::vector<std::uint8_t>& alive) {
  return static_cast<std::uint64_t>(std::count(alive.begin(), alive.end(), std::uint8_t{0}));
}

std::uint64_t mismatch(const std::vector<std::uint8_t>& alive, const std::vector<std::uint8_t>& reference) {
  std::uint64_t n = 0;
  for (std::size_t k = 0; k < alive.size() && k < reference.size(); ++k) n += alive[k] != reference[k] ? 1 : 0;
  return n;
}

// Squared distances of `xy` from `ref`, summed, and the largest.
struct PositionError {
  double sum_squares = 0.0;
  double max_squared = 0.0;
  std::size_t count = 0;
  void add(std::span<const double> xy, const std::vector<float>& ref) {
    for (std::size_t k = 0; k + 1 < xy.size() && k + 1 < ref.size(); k += 2) {
      const double dx = xy[k] - ref[k];
      const double dy = xy[k + 1] - ref[k + 1];
      const double d2 = dx * dx + dy * dy;
      sum_squares += d2;
      max_squared = std::max(max_squared, d2);
      ++count;
    }
  }
  double rms() const { return count > 0 ? std::sqrt(sum_squares / static_cast<double>(count)) : 0.0; }
  double max() const { return std::sqrt(max_squared); }
};

// Steps `scene` window by window: at_start(k) before window k, at_end(k, xy, state) at its
// end (xy in logical order, as run_sampled's). The one loop of the reference and the runs.
using WindowStart = std::function<void(std::size_t)>;
void run_windows(SweepScene& scene, std::int64_t horizon_ns, std::size_t windows, const WindowStart& at_start,
                 const SampleObserver& at_end) {
  std::vector<double> xy;
  for (std::size_t k = 0; k < windows; ++k) {
    at_start(k);
    const std::int64_t end_ns = static_cast<std::int64_t>(k + 1) * horizon_ns;
    while (scene.sim().time_ns() < end_ns) scene.substep();
    logical_positions(scene.sim().cloth(), xy);
    at_end(k, xy, scene.sim().cloth());
  }
}

}  // namespace

std::vector<std::int64_t> sample_times(std::int64_t duration_ns, std::int64_t every_ns) {
  std::vector<std::int64_t> times;
  for (std::int64_t t = every_ns; t < duration_ns; t += every_ns) times.push_back(t);
  times.push_back(duration_ns);
  return times;
}

void run_sampled(SweepScene& scene, std::span<const std::int64_t> times, std::int64_t duration_ns,
                 const SampleObserver& observe) {
  std::vector<double> before, after, interpolated;
  std::size_t next = 0;
  // A sample at t = 0 (or earlier) is the initial state itself.
  while (next < times.size() && times[next] <= scene.sim().time_ns()) {
    logical_positions(scene.sim().cloth(), interpolated);
    observe(next++, interpolated, scene.sim().cloth());
  }
  while (scene.sim().time_ns() < duration_ns) {
    const std::int64_t start_ns = scene.sim().time_ns();
    const std::int64_t h = scene.sim().def().step.timestep_ns;
    const bool sample_due = next < times.size() && times[next] <= start_ns + h;
    if (sample_due) logical_positions(scene.sim().cloth(), before);
    scene.substep();
    if (!sample_due) continue;
    logical_positions(scene.sim().cloth(), after);
    const std::int64_t end_ns = scene.sim().time_ns();
    while (next < times.size() && times[next] <= end_ns) {
      const double fraction = static_cast<double>(times[next] - start_ns) / static_cast<double>(end_ns - start_ns);
      interpolated.resize(after.size());
      for (std::size_t k = 0; k < after.size(); ++k) {
        interpolated[k] = before[k] + (after[k] - before[k]) * fraction;
      }
      observe(next++, interpolated, scene.sim().cloth());
    }
  }
}

std::vector<std::uint8_t> alive_links(const sim::Cloth& cloth) {
  std::vector<std::uint8_t> alive;
  alive.reserve(cloth.link_count());
  for (int r = 0; r < cloth.rows(); ++r) {
    for (int c = 0; c + 1 < cloth.columns(); ++c) {
      alive.push_back(cloth.horizontal_alive[cloth.horizontal_link_slot(r, c)] != 0.0f ? 1 : 0);
    }
  }
  for (int r = 0; r + 1 < cloth.rows(); ++r) {
    for (int c = 0; c < cloth.columns(); ++c) {
      alive.push_back(cloth.vertical_alive[cloth.vertical_link_slot(r, c)] != 0.0f ? 1 : 0);
    }
  }
  return alive;
}

ReferenceTrajectory record_reference(SweepScene& scene, std::span<const std::int64_t> times, std::int64_t duration_ns,
                                     RunAccuracy& self) {
  ReferenceTrajectory reference;
  reference.positions.resize(times.size());
  StrainTally strain;
  run_sampled(scene, times, duration_ns, [&](std::size_t index, std::span<const double> xy, const sim::Cloth& state) {
    // Floats: the sim's own positions are floats, so nothing of the reference is lost
    // beyond the interpolation's last bits, and a large grid's trajectory stays small.
    reference.positions[index].assign(xy.begin(), xy.end());
    strain.add(state, xy);
  });
  reference.alive = alive_links(scene.sim().cloth());
  self = RunAccuracy{};
  strain.write(self);
  self.links_torn = torn_count(reference.alive);
  return reference;
}

RunAccuracy measure_against(SweepScene& scene, const ReferenceTrajectory& reference,
                            std::span<const std::int64_t> times, std::int64_t duration_ns) {
  PositionError error;
  StrainTally strain;
  run_sampled(scene, times, duration_ns, [&](std::size_t index, std::span<const double> xy, const sim::Cloth& state) {
    error.add(xy, reference.positions[index]);
    strain.add(state, xy);
  });
  RunAccuracy out;
  strain.write(out);
  if (out.finite) {
    out.rms_error = error.rms();
    out.max_error = error.max();
  } else {
    out.rms_error = out.max_error = std::numeric_limits<double>::quiet_NaN();
  }
  const std::vector<std::uint8_t> alive = alive_links(scene.sim().cloth());
  out.links_torn = torn_count(alive);
  out.worst_torn_mismatch = mismatch(alive, reference.alive);
  out.torn_mismatch = static_cast<double>(out.worst_torn_mismatch);
  out.worst_rms_error = out.rms_error;
  out.worst_max_error = out.max_error;
  return out;
}

std::size_t window_count(std::int64_t duration_ns, std::int64_t horizon_ns) {
  return static_cast<std::size_t>(std::max<std::int64_t>(1, duration_ns / horizon_ns));
}

WindowReference record_window_reference(SweepScene& scene, std::int64_t horizon_ns, std::int64_t duration_ns,
                                        RunAccuracy& self) {
  WindowReference reference;
  reference.horizon_ns = horizon_ns;
  reference.timestep_ns = scene.sim().def().step.timestep_ns;
  const std::size_t windows = window_count(duration_ns, horizon_ns);
  StrainTally strain;
  run_windows(
      scene, horizon_ns, windows, [](std::size_t) {},
      [&](std::size_t k, std::span<const double> xy, const sim::Cloth& state) {
        reference.end_positions.emplace_back(xy.begin(), xy.end());
        reference.end_alive.push_back(alive_links(state));
        strain.add(state, xy);
        if (k + 1 < windows) {
          reference.starts.push_back(state);
          reference.starts_links_torn.push_back(scene.sim().links_torn());
        }
      });
  self = RunAccuracy{};
  strain.write(self);
  self.links_torn = torn_count(reference.end_alive.back());
  self.window_rms_error.assign(windows, 0.0);
  self.window_torn_mismatch.assign(windows, 0);
  return reference;
}

RunAccuracy measure_windows(SweepScene& scene, const WindowReference& reference, std::int64_t duration_ns) {
  const std::size_t windows = window_count(duration_ns, reference.horizon_ns);
  RunAccuracy out;
  StrainTally strain;
  double sum_rms = 0.0, sum_max = 0.0, sum_mismatch = 0.0;
  run_windows(
      scene, reference.horizon_ns, windows,
      [&](std::size_t k) {
        if (k == 0) return;  // every run starts from the same cloth at rest
        if (!scene.mutable_sim().load_cloth_state(reference.starts[k - 1], reference.starts_links_torn[k - 1],
                                                  reference.timestep_ns)) {
          throw std::runtime_error("sweep: the reference's cloth has another grid");
        }
      },
      [&](std::size_t k, std::span<const double> xy, const sim::Cloth& state) {
        PositionError error;
        error.add(xy, reference.end_positions[k]);
        strain.add(state, xy);
        const std::uint64_t torn = mismatch(alive_links(state), reference.end_alive[k]);
        out.window_rms_error.push_back(error.rms());
        out.window_torn_mismatch.push_back(torn);
        sum_rms += error.rms();
        sum_max += error.max();
        sum_mismatch += static_cast<double>(torn);
        out.worst_rms_error = std::max(out.worst_rms_error, error.rms());
        out.worst_max_error = std::max(out.worst_max_error, error.max());
        out.worst_torn_mismatch = std::max(out.worst_torn_mismatch, torn);
      });
  strain.write(out);
  const double n = static_cast<double>(windows);
  out.rms_error = sum_rms / n;
  out.max_error = sum_max / n;
  out.torn_mismatch = sum_mismatch / n;
  if (!out.finite) {
    out.rms_error = out.max_error = out.worst_rms_error = out.worst_max_error =
        std::numeric_limits<double>::quiet_NaN();
  }
  out.links_torn = torn_count(alive_links(scene.sim().cloth()));
  return out;
}

TearOutcome measure_tearing(SweepScene& scene, std::int64_t duration_ns) {
  TearOutcome out;
  while (scene.sim().time_ns() < duration_ns) {
    scene.substep();
    const sim::ClothMetrics m = sim::measure(scene.sim().cloth());
    out.max_strain = std::max(out.max_strain, m.max_strain);
    out.finite = out.finite && m.finite;
  }
  out.links_torn = torn_count(alive_links(scene.sim().cloth()));
  return out;
}

std::optional<double> StageCosts::tear_test_estimate() const {
  if (iterations < 2) return std::nullopt;
  const double estimate = first_pass - other_passes / static_cast<double>(iterations - 1);
  if (!(estimate > 0.0)) return std::nullopt;
  return estimate;
}

namespace {

// Adds the wall time since the previous mark to the part that just ended.
class StageClock final : public sim::StageObserver {
 public:
  void start() { last_ = std::chrono::steady_clock::now(); }
  void stage_done(sim::StageMark mark) override {
    const auto now = std::chrono::steady_clock::now();
    ns_[static_cast<std::size_t>(mark)] += std::chrono::duration<double, std::nano>(now - last_).count();
    last_ = now;
  }
  double ns(sim::StageMark mark) const { return ns_[static_cast<std::size_t>(mark)]; }

 private:
  std::chrono::steady_clock::time_point last_;
  std::array<double, sim::kStageMarks> ns_{};
};

}  // namespace

StageCosts time_stages(SweepScene& scene, std::int64_t duration_ns) {
  StageClock clock;
  scene.mutable_sim().set_stage_observer(&clock);
  while (scene.sim().time_ns() < duration_ns) {
    clock.start();
    scene.substep();
  }
  scene.mutable_sim().set_stage_observer(nullptr);
  const double per_s = 1.0 / std::max(1e-9, static_cast<double>(scene.sim().time_ns()) * 1e-9);
  using sim::StageMark;
  StageCosts c;
  c.input = clock.ns(StageMark::begin) * per_s;
  c.pointers = clock.ns(StageMark::pointers) * per_s;
  c.integrate = clock.ns(StageMark::integrate) * per_s;
  c.first_pass = clock.ns(StageMark::first_pass) * per_s;
  c.other_passes = clock.ns(StageMark::other_passes) * per_s;
  c.bounds = clock.ns(StageMark::bounds) * per_s;
  c.iterations = scene.sim().def().step.iterations;
  return c;
}

double asleep_fraction(SweepScene& scene, std::int64_t duration_ns) {
  while (scene.sim().time_ns() < duration_ns) scene.substep();
  const sim::SimCounters& c = scene.sim().counters();
  return c.substeps > 0 ? static_cast<double>(c.sleeping_substeps) / static_cast<double>(c.substeps) : 0.0;
}

namespace {
// This thread's CPU time, ns: what the stepping costs the core it runs on, without the
// time the host gives to other processes meanwhile.
double thread_cpu_ns() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) * 1e9 + static_cast<double>(t.tv_nsec);
}
}  // namespace

double time_stepping(SweepScene& scene, std::int64_t duration_ns) {
  const double start = thread_cpu_ns();
  while (scene.sim().time_ns() < duration_ns) scene.substep();
  const double cpu_ns = thread_cpu_ns() - start;
  const double simulated_s = static_cast<double>(scene.sim().time_ns()) * 1e-9;
  return simulated_s > 0.0 ? cpu_ns / simulated_s : 0.0;
}

}  // namespace curtain::app
