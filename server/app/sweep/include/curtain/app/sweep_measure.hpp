// What `curtain sweep` measures for one run: its cost (CPU time of the stepping alone)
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
#include <limits>
#include <optional>
#include <span>
#include <vector>

#include "curtain/app/sweep_scene.hpp"
#include "curtain/sim/cloth.hpp"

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

// A whole run is one window; with a horizon (measure_windows) every window is one. The
// error, the topology mismatch and their worst window. Plain runs: mean = worst.
struct RunAccuracy {
  // px. A whole run: RMS over every particle and sample of |x - x_ref|. Windows: the mean
  // over windows of each window's RMS over every particle at its end.
  double rms_error = 0.0;
  // px. A whole run: the max of the same. Windows: the mean over windows of each
  // window's max.
  double max_error = 0.0;
  double max_strain = 0.0;       // max over samples (window ends) of sim::measure's max_strain
  double rms_strain = 0.0;       // RMS over samples (window ends) of sim::measure's rms_strain
  std::uint64_t links_torn = 0;  // links broken at the end
  // Links whose alive flag differs from the reference's: at the end of the run, or the
  // mean over windows at each window's end.
  double torn_mismatch = 0.0;
  bool finite = true;  // every sampled position finite; errors are NaN when not
  // The worst window's RMS error, max error (px) and torn-link disagreement.
  double worst_rms_error = 0.0;
  double worst_max_error = 0.0;
  std::uint64_t worst_torn_mismatch = 0;
  std::vector<double> window_rms_error;  // per window, with a horizon; empty otherwise
  std::vector<std::uint64_t> window_torn_mismatch;
};

// Runs `scene` and records it as the reference (its own accuracy, error 0, in `self`).
ReferenceTrajectory record_reference(SweepScene& scene, std::span<const std::int64_t> times, std::int64_t duration_ns,
                                     RunAccuracy& self);

// Runs `scene` and compares it with the reference at the same sample times.
RunAccuracy measure_against(SweepScene& scene, const ReferenceTrajectory& reference,
                            std::span<const std::int64_t> times, std::int64_t duration_ns);

// Short horizons: the run is cut into windows of `horizon_ns`; every run restarts each
// window from the reference's state at its start (positions, previous positions rescaled
// to its own h, torn links; its pointers carry on) and is compared at its end, so the
// error is how far the motion drifts from the reference over one window, which stays
// meaningful when whole runs part for good. Window starts must be substep boundaries of
// every run (the caller checks that horizon_ns is a multiple of each h).
struct WindowReference {
  std::int64_t horizon_ns = 0;
  std::int64_t timestep_ns = 0;                      // the reference's h
  std::vector<sim::Cloth> starts;                    // the state at the start of window k + 1
  std::vector<std::uint64_t> starts_links_torn;      // and its torn links
  std::vector<std::vector<float>> end_positions;     // logical xy at the end of window k
  std::vector<std::vector<std::uint8_t>> end_alive;  // alive_links at the end of window k
};

// Whole windows in `duration_ns`, at least one.
std::size_t window_count(std::int64_t duration_ns, std::int64_t horizon_ns);

// Runs `scene` through window_count windows and records it (its own accuracy in `self`).
WindowReference record_window_reference(SweepScene& scene, std::int64_t horizon_ns, std::int64_t duration_ns,
                                        RunAccuracy& self);

// Runs `scene` window by window, each restarted from the reference, compared at its end.
RunAccuracy measure_windows(SweepScene& scene, const WindowReference& reference, std::int64_t duration_ns);

// How a whole run of the tearing scene (scripted_tearing_hands) ends: the peak strain of any
// live link over every substep (not only at sample times, so the stretch just before a link
// breaks is seen) and the links torn at the end.
struct TearOutcome {
  double max_strain = 0.0;
  std::uint64_t links_torn = 0;
  bool finite = true;
};
TearOutcome measure_tearing(SweepScene& scene, std::int64_t duration_ns);

// Where one run's time goes, ns of wall time per simulated second, from timing each part
// of every substep (sim::StageObserver). `input` is the substep's work before the step:
// the sample queue and, for a session, decoding its datagrams. The tear test is inside
// the first relaxation pass; tear_test_estimate() says what it adds.
struct StageCosts {
  double input = 0.0, pointers = 0.0, integrate = 0.0, first_pass = 0.0, other_passes = 0.0, bounds = 0.0;
  int iterations = 0;  // K of the run, for the estimate
  // Of the substeps of the same run with the config's sim.sleep settings (the timed runs
  // have sleep off), the fraction the cloth slept through: what sleep saves on this scene
  // (a sleeping substep runs no stage). nullopt when sim.sleep is off: nothing to measure.
  std::optional<double> asleep_fraction;
  // The tear test's cost: the first pass minus one of the others (which have no tear
  // test). nullopt when it cannot be told: K = 1 has no other pass to compare with, and an
  // estimate at or below 0 is timing noise (the test costs something), not a measurement.
  std::optional<double> tear_test_estimate() const;
  double total() const { return input + pointers + integrate + first_pass + other_passes + bounds; }
};
StageCosts time_stages(SweepScene& scene, std::int64_t duration_ns);

// Steps `scene` to `duration_ns` and returns the fraction of its substeps the cloth slept.
double asleep_fraction(SweepScene& scene, std::int64_t duration_ns);

// CPU nanoseconds of this thread per simulated second of stepping `scene` to `duration_ns`:
// only the substep loop is timed (the scene is built before the clock starts), and on a
// shared host the time other processes take the core does not count, as wall time would.
double time_stepping(SweepScene& scene, std::int64_t duration_ns);

}  // namespace curtain::app
