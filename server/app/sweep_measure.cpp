#include "server/app/sweep_measure.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "server/sim/metrics.hpp"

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
    finite_ = finite_ && m.finite &&
              std::all_of(xy.begin(), xy.end(), [](double v) { return std::isfinite(v); });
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

ReferenceTrajectory record_reference(SweepScene& scene, std::span<const std::int64_t> times,
                                     std::int64_t duration_ns, RunAccuracy& self) {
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
  double sum_squares = 0.0;
  double max_error = 0.0;
  std::size_t count = 0;
  StrainTally strain;
  run_sampled(scene, times, duration_ns, [&](std::size_t index, std::span<const double> xy, const sim::Cloth& state) {
    const std::vector<float>& ref = reference.positions[index];
    for (std::size_t k = 0; k + 1 < xy.size() && k + 1 < ref.size(); k += 2) {
      const double dx = xy[k] - ref[k];
      const double dy = xy[k + 1] - ref[k + 1];
      const double d2 = dx * dx + dy * dy;
      sum_squares += d2;
      max_error = std::max(max_error, d2);
      ++count;
    }
    strain.add(state, xy);
  });
  RunAccuracy out;
  strain.write(out);
  if (out.finite) {
    out.rms_error = count > 0 ? std::sqrt(sum_squares / static_cast<double>(count)) : 0.0;
    out.max_error = std::sqrt(max_error);
  } else {
    out.rms_error = out.max_error = std::numeric_limits<double>::quiet_NaN();
  }
  const std::vector<std::uint8_t> alive = alive_links(scene.sim().cloth());
  out.links_torn = torn_count(alive);
  for (std::size_t k = 0; k < alive.size() && k < reference.alive.size(); ++k) {
    out.torn_mismatch += alive[k] != reference.alive[k] ? 1 : 0;
  }
  return out;
}

double time_stepping(SweepScene& scene, std::int64_t duration_ns) {
  const auto start = std::chrono::steady_clock::now();
  while (scene.sim().time_ns() < duration_ns) scene.substep();
  const auto stop = std::chrono::steady_clock::now();
  const double wall_ns = std::chrono::duration<double, std::nano>(stop - start).count();
  const double simulated_s = static_cast<double>(scene.sim().time_ns()) * 1e-9;
  return simulated_s > 0.0 ? wall_ns / simulated_s : 0.0;
}

}  // namespace curtain::app
