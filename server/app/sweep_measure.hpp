// What `curtain sweep` measures for one run: its cost (wall time of the stepping alone)
// and its accuracy against a reference run of the same scene (docs/architecture.md,
// Measuring: bench and sweep).
//
// Runs with different h have their substep boundaries at different times, so states are
// compared at common sample times t_s: each run's positions at t_s are interpolated
// linearly between the two boundaries around it, x_n + (x_{n+1} - x_n)·(t_s - t_n)/h.
// Strain is a property of a state the sim really produced, so it is measured on the
// first boundary at or after t_s instead (an interpolated state's link lengths are not).
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "server/app/sweep_scene.hpp"
#include "server/sim/cloth.hpp"

namespace curtain::app {

// Sample times: every `every_ns` after 0 up to `duration_ns`, and `duration_ns` itself,
// so the end state is always compared.
std::vector<std::int64_t> sample_times(std::int64_t duration_ns, std::int64_t every_ns);

// Steps `scene` until its sim time reaches `duration_ns` (rounded up to a whole substep).
// At every sample time it calls observe(index, xy, state): xy holds each particle's
// interpolated position in logical row-major order (x0, y0, x1, y1, ...), and `state` is
// the cloth at the first boundary at or after the sample time.
using SampleObserver = std::function<void(std::size_t, std::span<const double>, const sim::Cloth&)>;
void run_sampled(SweepScene& scene, std::span<const std::int64_t> times, std::int64_t duration_ns,
                 const SampleObserver& observe);

// Every link's alive flag in logical order (horizontal links row-major, then vertical
// links row-major, as state_hash orders them).
std::vector<std::uint8_t> alive_links(const sim::Cloth& cloth);

// The reference run's trajectory: positions at every sample time and the final topology.
struct ReferenceTrajectory {
  std::vector<std::vector<float>> positions;  // per sample, as run_sampled's xy
  std::vector<std::uint8_t> alive;            // at the end
};

struct RunAccuracy {
  double rms_error = 0.0;   // px, RMS over every particle and sample of |x - x_ref|
  double max_error = 0.0;   // px, max of the same
  double max_strain = 0.0;  // max over samples of sim::measure's max_strain
  double rms_strain = 0.0;  // RMS over samples of sim::measure's rms_strain
  std::uint64_t links_torn = 0;     // links broken at the end
  std::uint64_t torn_mismatch = 0;  // links whose alive flag differs from the reference's at the end
  bool finite = true;               // every sampled position finite; errors are NaN when not
};

// Runs `scene` and records it as the reference (its own accuracy, error 0, in `self`).
ReferenceTrajectory record_reference(SweepScene& scene, std::span<const std::int64_t> times,
                                     std::int64_t duration_ns, RunAccuracy& self);

// Runs `scene` and compares it with the reference at the same sample times.
RunAccuracy measure_against(SweepScene& scene, const ReferenceTrajectory& reference,
                            std::span<const std::int64_t> times, std::int64_t duration_ns);

// Wall nanoseconds per simulated second of stepping `scene` to `duration_ns`: only the
// substep loop is timed (the scene is built before the clock starts).
double time_stepping(SweepScene& scene, std::int64_t duration_ns);

}  // namespace curtain::app
