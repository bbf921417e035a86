// Settings of the cloth core. Every field documents its unit, valid range and default at
// the point of declaration; the range is code there (a `<field>_range` member), which the
// config schema (config/src/schema.cpp) validates, so the sim itself may assume valid values.
// Each def's problem() says what is wrong with a def built by hand (a test, a tool): the
// first field outside its range, empty when there is none. Simulation, Cloth and
// StepConstants::from assert on it in builds with the sim's checks (assert.hpp).
#pragma once

#include <cstdint>
#include <limits>
#include <string>

#include "curtain/sim/value_range.hpp"

namespace curtain::sim {

enum class PinMode : std::uint8_t {
  top,         // the top row hangs from its rings (the original)
  bottom,      // the bottom row is fixed to the floor
  top_bottom,  // both edges
  corners,     // the four corner particles only
  none,        // nothing pinned: the cloth falls to the floor of the world box
  // The floor modes (new values go last, so the old ones keep their numbers). The bottom
  // row is pinned ON the world's floor line (floor_line()), and the rows are derived:
  // ClothDef::rows is not used (see floor_mode_rows() in cloth.hpp).
  floor,      // the bottom row is fixed on the floor line; the top hangs free
  top_floor,  // the top row hangs from its rings and the bottom row is fixed on the floor
};

// True for the modes that pin the bottom row on the floor line and derive the rows.
constexpr bool pins_on_floor(PinMode mode) { return mode == PinMode::floor || mode == PinMode::top_floor; }

struct ClothDef {
  // Particles per row. Default 81 (the original's 80 intervals).
  int columns = 81;
  static constexpr ValueRange columns_range{2, 4096};
  // Particles per column. Default 57 (the original's 56 intervals). Not used by the floor
  // pin modes ("floor", "top+floor"): there the rows are as many as fit between `top` and
  // the world's floor line at `spacing`, floor((floor - top) / spacing) + 1, spread evenly
  // so the bottom row lies exactly on the floor (each vertical gap at rest is `spacing`
  // plus less than spacing / (rows - 1), so the cloth starts that little bit taut).
  int rows = 57;
  static constexpr ValueRange rows_range{2, 4096};
  // Rest length of every structural link, world px. Default 5.
  float spacing = 5.0f;
  static constexpr ValueRange spacing_range{.min = 0, .max = 1000, .min_exclusive = true};
  // Which particles have inverse mass 0. Default top. The floor modes also decide the
  // rows (see `rows`).
  PinMode pin = PinMode::top;
  // On a pinned edge, pin every n-th particle (curtain rings); the last particle of the
  // edge is always pinned so both ends hang, and columns - 1 or more pins only the two
  // ends. Default 1 (every one).
  int pin_every = 1;
  static constexpr ValueRange pin_every_range{1, 4096};
  // Fraction of each link's error corrected per relaxation pass. Default 1 (the
  // original's stiffness). Below 1 the cloth stretches more.
  float stiffness = 1.0f;
  static constexpr ValueRange stiffness_range{.min = 0, .max = 1, .min_exclusive = true};
  // Top edge of the cloth at rest, world px from the top of the world box. Default 25
  // (the original's yStart). The cloth is centred horizontally.
  float top = 25.0f;
  static constexpr ValueRange top_range{0, 1e6};

  std::string problem() const;
};

struct WorldDef {
  // Size of the world box, px. Defaults 640 × 480 (the original window).
  float width = 640.0f;
  float height = 480.0f;
  static constexpr ValueRange size_range{1, 1e6};  // of width and of height
  // Reflect particles off the box edges (the original's behaviour). Default true.
  bool bounds = true;
  // Distance of the reflecting walls inside the box edges, px. Default 1 (the original
  // mirrors about a 1 px margin).
  float margin = 1.0f;
  static constexpr ValueRange margin_range{0, 100};

  std::string problem() const;
};

// The floor line, world px from the top: where the bottom wall reflects particles
// (the step's hi_y, the same float expression) and where the floor pin modes fix the
// bottom row.
inline float floor_line(const WorldDef& world) { return world.height - world.margin; }

struct TearDef {
  // Whether links may break at all. When false the tear test costs nothing. Default true.
  bool enabled = true;
  // A link breaks when its length exceeds this, world px; inf never tears. Default 50
  // (ten rest lengths, the original's curtainTearSensitivity).
  float distance = 50.0f;
  static constexpr ValueRange distance_range{
      .min = 0, .max = std::numeric_limits<double>::infinity(), .min_exclusive = true};

  std::string problem() const;
};

// The vector instructions the step's kernels run on (sim.simd; server/sim/include/curtain/sim/simd.hpp).
// Every target does the same IEEE operations in the same order, so the state is
// bit-identical on all of them: the choice changes speed only. New values go last.
enum class SimdTarget : std::uint8_t {
  automatic,  // the best target this CPU runs (the key's "auto")
  scalar,     // one lane, no vector instructions: the reference
  sse2,       // x86-64 baseline: Highway's 128-bit emulation, compiled for SSE2
  sse4,       // SSE4.1/4.2, 4 lanes
  avx2,       // AVX2 (with BMI2, FMA and F16C present, FMA unused), 8 lanes
  avx512,     // AVX-512 F/VL/DQ/BW, 16 lanes
  neon,       // aarch64 Advanced SIMD, 4 lanes
  sve,        // aarch64 SVE, the CPU's vector length
  sve2,       // aarch64 SVE2
};

// How a pointer's influence depends on distance and on time (pointer.profile).
enum class InfluenceProfile : std::uint8_t {
  // The original's rule: a particle inside the radius takes the pointer's motion of this
  // substep as its velocity, one outside is untouched; a sample's motion is spread over
  // round(Δt / h) whole substeps. Discontinuous in distance and in time, so which
  // particles a hand catches depends on h and runs at different h part for good.
  original,
  // Continuous in both, so the motion converges as h -> 0: a particle's velocity is drawn
  // towards the pointer's at the rate w(d) / kSmoothFollowNs, w(d) = (1 - d²/r²)² (1 on
  // the pointer's path, falling to 0 at the influence radius r with zero slope: C¹ in d,
  // smooth in position), integrated per substep as a fraction w·(1 - e^(-h/τ)); and a
  // sample's motion is spread over exactly Δt of sim time (the last substep it covers
  // takes only its part), not over a whole number of substeps.
  smooth,
};

struct PointerDef {
  // Particles closer than this to a pointer's previous→current segment take its
  // displacement as their velocity (the smooth profile: their influence falls to 0 at
  // this distance). World px. Default 15.
  float influence_radius = 15.0f;
  static constexpr ValueRange influence_radius_range{0, 1e4};
  // Particles closer than this to a tearing pointer's segment lose all their links.
  // World px. Default 8.
  float tear_radius = 8.0f;
  static constexpr ValueRange tear_radius_range{0, 1e4};
  // Multiplies the displacement a pointer gives to the particles it influences.
  // Default 1 (the original's rule). Each input mapping multiplies it again.
  float force_scale = 1.0f;
  static constexpr ValueRange force_scale_range{0, 100};
  // A source that sends nothing for this long ends; its next sample is a re-entry.
  // Nanoseconds. Default 500 ms.
  std::int64_t timeout_ns = 500'000'000;
  // In milliseconds, the unit of its key pointer.timeout_ms (1 ms to 1 h), not ns.
  static constexpr ValueRange timeout_ms_range{1, 3.6e6};
  // How influence depends on distance and time (see InfluenceProfile). Default original,
  // bit-identical to the rule before the choice existed.
  InfluenceProfile profile = InfluenceProfile::original;
  // The smooth profile's time constant τ: a particle on a moving pointer's path takes
  // 1 - 1/e of the velocity difference in this time (at h = 15 ms, 26 % per substep).
  // Nanoseconds; 50 ms. Why so soft: a hand that grips harder gathers the cloth it
  // sweeps into a crumple whose motion is chaotic (on armsup.synapse at h = 0.5 ms, K = 3,
  // 1e-5 px grew to 3.3 px RMS in 0.5 s at τ = 5 ms, 0.035 px at 50 ms), so no h could be
  // accurate. Fixed, no key: it sets the feel (docs/performance.md, Speed against accuracy with hands).
  static constexpr std::int64_t kSmoothFollowNs = 50'000'000;

  std::string problem() const;
};

struct StepDef {
  // h: the fixed substep length. Nanoseconds. Default 15 ms.
  std::int64_t timestep_ns = 15'000'000;
  // In milliseconds, the unit of its key sim.timestep_ms, not ns.
  static constexpr ValueRange timestep_ms_range{0.1, 100};
  // K: relaxation passes per substep. Default 3.
  int iterations = 3;
  static constexpr ValueRange iterations_range{1, 1000};
  // Acceleration of gravity, world px/s², positive is down. Default 196: the original's
  // nominal 392 entered its update as 0.5·a·dt², so 196 is the acceleration it actually
  // showed. This sim uses the exact position-Verlet term a·h².
  float gravity = 196.0f;
  static constexpr ValueRange gravity_range{-1e6, 1e6};
  // Gravity on or off (the 'g' key). Default on.
  bool gravity_enabled = true;
  // Velocity damping rate, 1/s: velocity decays as exp(-damping·t) whatever h is.
  // Default 0.15, which equals the original's per-step factor (1 - 10·dt²) at its 15 ms
  // step.
  float damping = 0.15f;
  static constexpr ValueRange damping_range{0, 1000};
  // Sleep: with no pointer active, when no free particle has moved more than
  // sleep_speed·h in any substep for sleep_delay_ns, the step stages stop running
  // until something wakes the cloth (a pointer, restart, gravity, a config change).
  // Deterministic: it depends on the state only. Default on.
  bool sleep = true;
  // px/s. Default 0.5 px/s (invisible on a projector).
  float sleep_speed = 0.5f;
  static constexpr ValueRange sleep_speed_range{0, 1000};
  // How long the cloth must stay below sleep_speed before it sleeps. Nanoseconds.
  // Default 3 s.
  std::int64_t sleep_delay_ns = 3'000'000'000;
  // In seconds, the unit of its key sim.sleep_after_s (0 to 1 day), not ns.
  static constexpr ValueRange sleep_delay_s_range{0, 86400};
  // Most substeps per frame; time beyond them is dropped and counted
  // (sim::FixedStepClock). Default 5 (the original's cap).
  int max_substeps = 5;
  static constexpr ValueRange max_substeps_range{1, 1000};
  // Threads stepping the cloth: the app hands the step an Executor of this many
  // workers. kAutoThreads (the key's "auto", the default) picks by the cloth's size
  // (auto_threads in cloth.hpp). Results are bit-identical for any value.
  static constexpr int kAutoThreads = 0;
  int threads = kAutoThreads;
  static constexpr ValueRange threads_range{1, 64};  // of a number given; or "auto"
  // The kernels' vector instructions. Default automatic: the best this CPU has. A
  // forced target must be one the CPU runs (simd_target_available(); the config refuses
  // others). The state is bit-identical for every target.
  SimdTarget simd = SimdTarget::automatic;

  std::string problem() const;
};

// Everything the cloth core needs. Built by config/ from the file and --set overrides.
struct SimDef {
  ClothDef cloth;
  WorldDef world;
  StepDef step;
  TearDef tear;
  PointerDef pointer;

  // The first problem of its parts, the field named by its path ("cloth.spacing = 0 is
  // outside (0, 1000]"); empty when every field is in its range.
  std::string problem() const;
};

}  // namespace curtain::sim
