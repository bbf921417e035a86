// Settings of the cloth core. Every field documents its unit, valid range and default at
// the point of declaration; the config schema (config/schema.cpp) repeats the ranges and
// validates them, so the sim itself may assume valid values.
#pragma once

#include <cstdint>

namespace curtain::sim {

enum class PinMode : std::uint8_t {
  top,         // the top row hangs from its rings (the original)
  bottom,      // the bottom row is fixed to the floor
  top_bottom,  // both edges
  corners,     // the four corner particles only
  none,        // nothing pinned: the cloth falls to the floor of the world box
};

struct ClothDef {
  // Particles per row. Range [2, 4096]. Default 81 (the original's 80 intervals).
  int columns = 81;
  // Particles per column. Range [2, 4096]. Default 57 (the original's 56 intervals).
  int rows = 57;
  // Rest length of every structural link, world px. Range (0, 1000]. Default 5.
  float spacing = 5.0f;
  // Which particles have inverse mass 0. Default top.
  PinMode pin = PinMode::top;
  // On a pinned edge, pin every n-th particle (curtain rings); the last particle of the
  // edge is always pinned so both ends hang. Range [1, columns]. Default 1 (every one).
  int pin_every = 1;
  // Fraction of each link's error corrected per relaxation pass. Range (0, 1].
  // Default 1 (the original's stiffness). Below 1 the cloth stretches more.
  float stiffness = 1.0f;
  // Top edge of the cloth at rest, world px from the top of the world box. Range
  // [0, 1e6]. Default 25 (the original's yStart). The cloth is centred horizontally.
  float top = 25.0f;
};

struct WorldDef {
  // Size of the world box, px. Range [1, 1e6]. Defaults 640 × 480 (the original window).
  float width = 640.0f;
  float height = 480.0f;
  // Reflect particles off the box edges (the original's behaviour). Default true.
  bool bounds = true;
  // Distance of the reflecting walls inside the box edges, px. Range [0, 100]. Default 1
  // (the original mirrors about a 1 px margin).
  float margin = 1.0f;
};

struct TearDef {
  // Whether links may break at all. When false the tear test costs nothing. Default true.
  bool enabled = true;
  // A link breaks when its length exceeds this, world px. Range (0, inf]; inf never
  // tears. Default 50 (ten rest lengths, the original's curtainTearSensitivity).
  float distance = 50.0f;
};

struct PointerDef {
  // Particles closer than this to a pointer's previous→current segment take its
  // displacement as their velocity. World px, range [0, 1e4]. Default 15.
  float influence_radius = 15.0f;
  // Particles closer than this to a tearing pointer's segment lose all their links.
  // World px, range [0, 1e4]. Default 8.
  float tear_radius = 8.0f;
  // Multiplies the displacement a pointer gives to the particles it influences.
  // Range [0, 100]. Default 1 (the original's rule). Each input mapping multiplies it again.
  float force_scale = 1.0f;
  // A source that sends nothing for this long ends; its next sample is a re-entry.
  // Nanoseconds, range [1 ms, 1 h]. Default 500 ms.
  std::int64_t timeout_ns = 500'000'000;
};

struct StepDef {
  // h: the fixed substep length. Nanoseconds, range [0.1 ms, 100 ms]. Default 15 ms.
  std::int64_t timestep_ns = 15'000'000;
  // K: relaxation passes per substep. Range [1, 1000]. Default 3.
  int iterations = 3;
  // Acceleration of gravity, world px/s², positive is down. Range [-1e6, 1e6].
  // Default 196: the original's nominal 392 entered its update as 0.5·a·dt², so 196 is
  // the acceleration it actually showed. This sim uses the exact position-Verlet term a·h².
  float gravity = 196.0f;
  // Gravity on or off (the 'g' key). Default on.
  bool gravity_enabled = true;
  // Velocity damping rate, 1/s: velocity decays as exp(-damping·t) whatever h is.
  // Range [0, 1000]. Default 0.15, which equals the original's per-step factor
  // (1 - 10·dt²) at its 15 ms step.
  float damping = 0.15f;
  // Sleep: with no pointer active, when no free particle has moved more than
  // sleep_speed·h in any substep for sleep_delay_ns, the step stages stop running
  // until something wakes the cloth (a pointer, restart, gravity, a config change).
  // Deterministic: it depends on the state only. Default on.
  bool sleep = true;
  // px/s, range [0, 1000]. Default 0.5 px/s (invisible on a projector).
  float sleep_speed = 0.5f;
  // How long the cloth must stay below sleep_speed before it sleeps. Nanoseconds,
  // range [0, 1 day]. Default 3 s.
  std::int64_t sleep_delay_ns = 3'000'000'000;
  // Most substeps per frame; time beyond them is dropped and counted
  // (sim::FixedStepClock). Range [1, 1000]. Default 5 (the original's cap).
  int max_substeps = 5;
  // Threads stepping the cloth: the app hands the step an Executor of this many
  // workers. Range [1, 64]. Default 1. Results are bit-identical for any value.
  int threads = 1;
};

// Everything the cloth core needs. Built by config/ from the file and --set overrides.
struct SimDef {
  ClothDef cloth;
  WorldDef world;
  StepDef step;
  TearDef tear;
  PointerDef pointer;
};

}  // namespace curtain::sim
