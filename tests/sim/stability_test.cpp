// Numerical stability at the extremes (docs/architecture.md, The step: Stability).
//
// Every case drives the sim through a scripted session and checks, after every substep:
//  * every position and previous position is finite;
//  * with bounds on, every free particle lies inside the world box walls
//    (world.margin <= x <= width - margin, same for y), up to 1e-3 px of float rounding;
//  * links only break: links_alive never increases, and the tear count is exact
//    (counters().tears_total and links_torn() both equal link_count - links_alive);
//  * pinned particles sit bit for bit on their rest positions (and so do their previous
//    positions: a pinned particle has no velocity).
// The suites cover the documented range of each setting (defs.hpp), pointer samples that
// jump or are not finite, a long frame hitch, a fully pinned and a fully torn cloth,
// zero-length links, and a one-hour soak.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "curtain/sim/fixed_step.hpp"
#include "curtain/sim/metrics.hpp"
#include "curtain/sim/simulation.hpp"
#include "tests/sim/scene.hpp"

// The soak is far too slow under the sanitizers (tools/test runs the sim tests under
// ASan + UBSan); GCC defines __SANITIZE_ADDRESS__, Clang answers __has_feature.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define CURTAIN_TEST_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || __has_feature(memory_sanitizer) || \
    __has_feature(undefined_behavior_sanitizer)
#define CURTAIN_TEST_SANITIZED 1
#endif
#endif
#ifndef CURTAIN_TEST_SANITIZED
#define CURTAIN_TEST_SANITIZED 0
#endif

namespace curtain::sim {
namespace {

// gtest prints a case by its name (ctest lists the tests by it) instead of dumping bytes.
template <class Case>
requires requires(const Case& c) { c.name; }
void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

using testing::default_scene;
using testing::kMs;
using testing::SplitExecutor;

constexpr std::int64_t kSecond = 1000 * kMs;
constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr std::size_t kPointerSlots = 4;

std::uint32_t bits(float v) { return std::bit_cast<std::uint32_t>(v); }

// ---- the invariants ---------------------------------------------------------------------

// Logical (row, column) of storage index i, for messages.
std::string where(const Cloth& c, std::size_t i) {
  const std::size_t columns = static_cast<std::size_t>(c.columns());
  const int r = static_cast<int>(i / columns);
  const int j = static_cast<int>(i % columns);
  const int col = j < c.even_count() ? 2 * j : 2 * (j - c.even_count()) + 1;
  return "particle (" + std::to_string(r) + ", " + std::to_string(col) + ")";
}

std::string xy(float x, float y) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%.9g, %.9g)", static_cast<double>(x), static_cast<double>(y));
  return buf;
}

// Checks the invariants listed at the top of the file against the state at the previous
// call. Construct it before the first substep; call restarted() after every restart().
class Invariants {
 public:
  explicit Invariants(const Simulation& sim) { restarted(sim); }

  void restarted(const Simulation& sim) {
    alive_ = sim.cloth().links_alive();
    tears_before_ = sim.counters().tears_total - sim.links_torn();
  }

  ::testing::AssertionResult hold(const Simulation& sim) {
    const Cloth& c = sim.cloth();
    const WorldDef& world = sim.def().world;
    // Compared in double, so the slack is not lost to rounding at large box sizes.
    constexpr double kSlack = 1e-3;
    const double lo_x = static_cast<double>(world.margin) - kSlack;
    const double hi_x = static_cast<double>(world.width) - world.margin + kSlack;
    const double lo_y = static_cast<double>(world.margin) - kSlack;
    const double hi_y = static_cast<double>(world.height) - world.margin + kSlack;
    for (std::size_t i = 0; i < c.particle_count(); ++i) {
      const float x = c.x[i], y = c.y[i], px = c.prev_x[i], py = c.prev_y[i];
      if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(px) || !std::isfinite(py)) {
        return ::testing::AssertionFailure()
               << where(c, i) << " is not finite: position " << xy(x, y) << ", previous " << xy(px, py);
      }
      if (c.inv_mass[i] == 0.0f) {
        if (bits(x) != bits(c.rest_x[i]) || bits(y) != bits(c.rest_y[i]) || bits(px) != bits(c.rest_x[i]) ||
            bits(py) != bits(c.rest_y[i])) {
          return ::testing::AssertionFailure()
                 << "pinned " << where(c, i) << " moved off its rest position " << xy(c.rest_x[i], c.rest_y[i])
                 << ": position " << xy(x, y) << ", previous " << xy(px, py);
        }
      } else if (world.bounds && (x < lo_x || x > hi_x || y < lo_y || y > hi_y)) {
        return ::testing::AssertionFailure()
               << "free " << where(c, i) << " at " << xy(x, y) << " left the walls [" << world.margin << ", "
               << world.width - world.margin << "] x [" << world.margin << ", " << world.height - world.margin << "]";
      }
    }
    const std::size_t alive = c.links_alive();
    if (alive > alive_) {
      return ::testing::AssertionFailure() << "links_alive rose from " << alive_ << " to " << alive;
    }
    alive_ = alive;
    const std::uint64_t torn = c.link_count() - alive;
    if (sim.links_torn() != torn) {
      return ::testing::AssertionFailure()
             << "links_torn() is " << sim.links_torn() << " but " << torn << " links are torn";
    }
    if (sim.counters().tears_total - tears_before_ != torn) {
      return ::testing::AssertionFailure() << "counters().tears_total is " << sim.counters().tears_total << " but "
                                           << tears_before_ << " + " << torn << " links were torn";
    }
    return ::testing::AssertionSuccess();
  }

 private:
  std::size_t alive_ = 0;
  std::uint64_t tears_before_ = 0;  // tears of the cloths before the last restart
};

// Runs `count` substeps, checking the invariants after each. Stops at the first failure.
::testing::AssertionResult run_checked(Simulation& sim, Executor& exec, Invariants& inv, std::int64_t count) {
  for (std::int64_t i = 0; i < count; ++i) {
    sim.substep(exec);
    if (auto ok = inv.hold(sim); !ok) {
      return ok << " (after substep " << sim.counters().substeps << ", sim time "
                << static_cast<double>(sim.time_ns()) * 1e-9 << " s)";
    }
  }
  return ::testing::AssertionSuccess();
}

std::unique_ptr<Executor> make_executor(int parts) {
  if (parts <= 1) return std::make_unique<InlineExecutor>();
  return std::make_unique<SplitExecutor>(parts);
}

// ---- scenes and pointer scripts ---------------------------------------------------------

// The cloth's rectangle at rest.
struct Rect {
  float left, top, right, bottom;
  float width() const { return right - left; }
  float height() const { return bottom - top; }
  float at_x(float f) const { return left + f * width(); }
  float at_y(float f) const { return top + f * height(); }
};

Rect rest_rect(const SimDef& def) {
  const float w = static_cast<float>(def.cloth.columns - 1) * def.cloth.spacing;
  const float h = static_cast<float>(def.cloth.rows - 1) * def.cloth.spacing;
  const float left = def.world.width / 2.0f - w / 2.0f;
  return Rect{left, def.cloth.top, left + w, def.cloth.top + h};
}

// A grid in a world box scaled to it the way `curtain bench` scales it (bench_command.cpp).
SimDef grid_scene(int columns, int rows, float spacing = 5.0f) {
  SimDef def = default_scene();
  def.cloth.columns = columns;
  def.cloth.rows = rows;
  def.cloth.spacing = spacing;
  def.world.width = 1.6f * static_cast<float>(columns - 1) * spacing + 2.0f;
  def.world.height = (480.0f / 280.0f) * static_cast<float>(rows - 1) * spacing + 25.0f;
  def.tear.distance = 10.0f * spacing;
  return def;
}

// Samples of one straight stroke at 30 Hz (a Kinect bridge's rate), both ends included.
void stroke(std::vector<PointerSample>& out, std::uint32_t source, std::int64_t t0, std::int64_t duration, float x0,
            float y0, float x1, float y1, PointerAction action = PointerAction::influence, float strength = 1.0f) {
  constexpr std::int64_t kSampleNs = 33'333'333;
  const std::int64_t n = std::max<std::int64_t>(1, (duration + kSampleNs - 1) / kSampleNs);
  for (std::int64_t k = 0; k <= n; ++k) {
    const float f = static_cast<float>(static_cast<double>(k) / static_cast<double>(n));
    PointerSample s;
    s.source = source;
    s.time_ns = t0 + duration * k / n;
    s.x = x0 + (x1 - x0) * f;
    s.y = y0 + (y1 - y0) * f;
    s.strength = strength;
    s.action = action;
    out.push_back(s);
  }
}

void leave(std::vector<PointerSample>& out, std::uint32_t source, std::int64_t t) {
  PointerSample s;
  s.source = source;
  s.time_ns = t;
  s.kind = SampleKind::end;
  out.push_back(s);
}

void sort_by_time(std::vector<PointerSample>& t) {
  std::stable_sort(t.begin(), t.end(), [](const auto& a, const auto& b) { return a.time_ns < b.time_ns; });
}

// A visitor's session scaled to the scene and to `duration`: a hand pushes across the
// cloth and back, a second hand flicks fast through its lower part, a tearing hand cuts
// diagonally, then the first hand grabs the middle and drags it past the floor and the
// right wall of the world box and holds it there. The last 10% is quiet.
std::vector<PointerSample> visitor_session(const SimDef& def, std::int64_t duration, bool tearing_hand,
                                           float strength) {
  const Rect r = rest_rect(def);
  auto at = [duration](int percent) { return duration * percent / 100; };
  std::vector<PointerSample> t;
  stroke(t, 0, at(5), at(20), r.left - 10.0f, r.at_y(0.5f), r.right + 10.0f, r.at_y(0.5f), PointerAction::influence,
         strength);
  stroke(t, 0, at(25) + 1, at(10), r.right + 10.0f, r.at_y(0.4f), r.at_x(0.3f), r.at_y(0.4f), PointerAction::influence,
         strength);
  leave(t, 0, at(35) + 1);
  stroke(t, 1, at(30), std::min(100 * kMs, at(5)), r.left, r.at_y(0.7f), r.right, r.at_y(0.75f),
         PointerAction::influence, strength);
  leave(t, 1, at(36));
  if (tearing_hand) {
    stroke(t, 2, at(40), at(15), r.at_x(0.2f), r.at_y(0.3f), r.at_x(0.6f), r.at_y(0.9f), PointerAction::tear);
    leave(t, 2, at(55) + 1);
  }
  stroke(t, 0, at(60), at(10), r.at_x(0.5f), r.at_y(0.5f), r.at_x(0.5f), r.at_y(0.5f), PointerAction::influence,
         strength);
  stroke(t, 0, at(70) + 1, at(15), r.at_x(0.5f), r.at_y(0.5f), def.world.width * 1.1f, def.world.height * 1.2f,
         PointerAction::influence, strength);
  stroke(t, 0, at(85) + 1, at(5), def.world.width * 1.1f, def.world.height * 1.2f, def.world.width * 1.1f,
         def.world.height * 1.2f, PointerAction::influence, strength);
  leave(t, 0, at(90) + 1);
  sort_by_time(t);
  return t;
}

// ---- Extremes: every setting at and near the ends of its documented range ----------

enum class Tears { any, none, some };

struct ExtremeCase {
  std::string name;
  SimDef def;
  std::int64_t substeps = 0;  // 0: about 2 s of sim time, 400 to 8000 substeps
  int parts = 1;              // executor tasks (SplitExecutor when > 1)
  float strength = 1.0f;      // the hands' displacement multiplier
  bool tearing_hand = true;
  Tears tears = Tears::any;
};

std::int64_t substeps_of(const ExtremeCase& c) {
  if (c.substeps > 0) return c.substeps;
  return std::clamp<std::int64_t>(2 * kSecond / c.def.step.timestep_ns, 400, 8000);
}

// "0.1" -> "0_1": test names may hold only letters, digits and underscores.
std::string id(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  std::string s = buf;
  for (char& ch : s) {
    if (ch == '.') ch = '_';
    if (ch == '-') ch = 'm';
    if (ch == '+') ch = 'p';
  }
  return s;
}

// Every case struct has a readable `name`, used as the test's name.
template <class Case>
std::string param_name(const ::testing::TestParamInfo<Case>& p) {
  return p.param.name;
}

class Extremes : public ::testing::TestWithParam<ExtremeCase> {};

TEST_P(Extremes, StaysFiniteInTheBoxWithExactTearsAndFixedPins) {
  const ExtremeCase& c = GetParam();
  const std::int64_t substeps = substeps_of(c);
  Simulation sim(c.def, kPointerSlots);
  const auto exec = make_executor(c.parts);
  const std::int64_t duration = substeps * c.def.step.timestep_ns;
  for (const PointerSample& s : visitor_session(c.def, duration, c.tearing_hand, c.strength)) sim.push(s);
  const std::uint64_t at_rest = state_hash(sim.cloth());
  Invariants inv(sim);  // not checked at rest: with a wide margin the cloth starts outside the walls
  ASSERT_TRUE(run_checked(sim, *exec, inv, substeps));

  EXPECT_EQ(sim.counters().substeps, substeps);
  EXPECT_GT(sim.counters().samples_applied, 0u);
  EXPECT_EQ(sim.counters().samples_rejected, 0u);
  EXPECT_NE(state_hash(sim.cloth()), at_rest) << "the session must have changed the cloth";
  switch (c.tears) {
    case Tears::none:
      EXPECT_EQ(sim.counters().tears_total, 0u);
      EXPECT_EQ(sim.cloth().links_alive(), sim.cloth().link_count());
      break;
    case Tears::some:
      EXPECT_GT(sim.counters().tears_total, 0u);
      break;
    case Tears::any:
      break;
  }
}

ExtremeCase with(std::string name, SimDef def) {
  ExtremeCase c;
  c.name = std::move(name);
  c.def = def;
  return c;
}

std::vector<ExtremeCase> timestep_cases() {
  std::vector<ExtremeCase> cases;
  // The documented range of h is [0.1 ms, 100 ms].
  for (std::int64_t h_us : {100, 250, 1000, 5000, 15000, 33333, 50000, 100000}) {
    SimDef def = default_scene();
    def.step.timestep_ns = h_us * 1000;
    cases.push_back(with("h_" + id(static_cast<double>(h_us) / 1000.0) + "ms", def));
  }
  {
    // The worst corner: the longest step, a single pass, the softest cloth, heavy gravity.
    SimDef def = default_scene();
    def.step.timestep_ns = 100 * kMs;
    def.step.iterations = 1;
    def.cloth.stiffness = 0.01f;
    def.step.gravity = 100.0f * 196.0f;
    cases.push_back(with("h_100ms_OneIterationSoftHeavy", def));
  }
  {
    SimDef def = default_scene();
    def.step.timestep_ns = 100'000;
    def.step.iterations = 50;
    cases.push_back(with("h_0_1ms_FiftyIterations", def));
    cases.back().substeps = 1500;
  }
  return cases;
}

std::vector<ExtremeCase> iteration_cases() {
  std::vector<ExtremeCase> cases;
  for (int k : {1, 2, 3, 10, 50, 200}) {
    SimDef def = default_scene();
    def.step.iterations = k;
    cases.push_back(with("K_" + std::to_string(k), def));
    if (k >= 50) cases.back().substeps = 400;
  }
  {
    SimDef def = default_scene();
    def.step.iterations = 1000;  // the top of the documented range
    cases.push_back(with("K_1000", def));
    cases.back().substeps = 100;
  }
  {
    SimDef def = default_scene();
    def.step.iterations = 200;
    def.step.timestep_ns = 100 * kMs;
    cases.push_back(with("K_200_h_100ms", def));
    cases.back().substeps = 400;
  }
  return cases;
}

std::vector<ExtremeCase> stiffness_cases() {
  std::vector<ExtremeCase> cases;
  for (float k : {0.01f, 0.1f, 0.5f, 0.9f, 0.99f, 1.0f}) {
    SimDef def = default_scene();
    def.cloth.stiffness = k;
    cases.push_back(with("k_" + id(static_cast<double>(k)), def));
  }
  {
    SimDef def = default_scene();
    def.cloth.stiffness = 0.01f;
    def.step.iterations = 200;
    cases.push_back(with("k_0_01_K_200", def));
    cases.back().substeps = 400;
  }
  {
    SimDef def = default_scene();
    def.cloth.stiffness = 1.0f;
    def.step.iterations = 1;
    def.step.timestep_ns = 100 * kMs;
    cases.push_back(with("k_1_K_1_h_100ms", def));
  }
  return cases;
}

std::vector<ExtremeCase> grid_cases() {
  std::vector<ExtremeCase> cases;
  struct Grid {
    int columns, rows;
    std::int64_t substeps;
    int parts;
  };
  // 256×256 and up take the one-task wavefront relaxation; the split ones take the
  // set-by-set path with several tasks.
  for (Grid g : {Grid{2, 2, 2000, 1}, Grid{3, 2, 2000, 1}, Grid{2, 3, 2000, 1}, Grid{3, 3, 2000, 1},
                 Grid{2, 57, 1000, 1}, Grid{81, 2, 1000, 1}, Grid{81, 57, 1000, 1}, Grid{81, 57, 1000, 3},
                 Grid{7, 5, 1000, 2}, Grid{256, 256, 60, 1}, Grid{256, 256, 30, 7}, Grid{4096, 2, 200, 1},
                 Grid{2, 4096, 100, 1}, Grid{1024, 1024, 6, 1}, Grid{1024, 1024, 4, 2}}) {
    std::string name = "grid_" + std::to_string(g.columns) + "x" + std::to_string(g.rows);
    if (g.parts > 1) name.append("_").append(std::to_string(g.parts)).append("tasks");
    ExtremeCase c = with(name, grid_scene(g.columns, g.rows));
    c.substeps = g.substeps;
    c.parts = g.parts;
    cases.push_back(c);
  }
  // The ends of the spacing range, (0, 1000] px.
  for (float spacing : {0.05f, 1000.0f}) {
    ExtremeCase c = with("grid_81x57_spacing_" + id(static_cast<double>(spacing)), grid_scene(81, 57, spacing));
    c.substeps = 1000;
    cases.push_back(c);
  }
  return cases;
}

std::vector<ExtremeCase> gravity_cases() {
  std::vector<ExtremeCase> cases;
  for (float g : {0.0f, 196.0f * 100.0f, -196.0f * 100.0f, 1e6f, -1e6f}) {
    SimDef def = default_scene();
    def.step.gravity = g;
    cases.push_back(with("g_" + id(static_cast<double>(g)), def));
  }
  {
    SimDef def = default_scene();
    def.step.gravity_enabled = false;
    cases.push_back(with("gravity_off", def));
  }
  {
    SimDef def = default_scene();
    def.step.gravity = 1e6f;
    def.step.timestep_ns = 100 * kMs;
    def.step.damping = 0.0f;
    cases.push_back(with("g_1e6_h_100ms_undamped", def));
  }
  {
    SimDef def = default_scene();
    def.step.gravity = 196.0f * 100.0f;
    def.cloth.pin = PinMode::none;
    cases.push_back(with("g_19600_nothing_pinned", def));
  }
  return cases;
}

std::vector<ExtremeCase> tear_cases() {
  std::vector<ExtremeCase> cases;
  {
    // Just above rest: almost any stretch tears, starting with gravity's first step.
    SimDef def = default_scene();
    def.tear.distance = def.cloth.spacing * 1.0001f;
    ExtremeCase c = with("distance_just_above_rest", def);
    c.tears = Tears::some;
    cases.push_back(c);
  }
  {
    SimDef def = default_scene();
    def.tear.distance = def.cloth.spacing * 1.0001f;
    def.step.gravity = 196.0f * 100.0f;
    def.step.iterations = 1;
    ExtremeCase c = with("distance_just_above_rest_heavy_one_pass", def);
    c.tears = Tears::some;
    cases.push_back(c);
  }
  {
    // Infinite: nothing ever tears, however hard the hands pull (no tearing hand here,
    // it cuts links whatever the distance).
    SimDef def = default_scene();
    def.tear.distance = kInf;
    ExtremeCase c = with("distance_infinite", def);
    c.tearing_hand = false;
    c.strength = 20.0f;
    c.tears = Tears::none;
    cases.push_back(c);
  }
  {
    // The control for the case above: the same session does tear at the default distance.
    ExtremeCase c = with("distance_default_same_session", default_scene());
    c.tearing_hand = false;
    c.strength = 20.0f;
    c.tears = Tears::some;
    cases.push_back(c);
  }
  {
    SimDef def = default_scene();
    def.tear.distance = kInf;
    def.step.gravity = 1e6f;
    ExtremeCase c = with("distance_infinite_g_1e6", def);
    c.tearing_hand = false;
    c.tears = Tears::none;
    cases.push_back(c);
  }
  {
    SimDef def = default_scene();
    def.tear.enabled = false;
    ExtremeCase c = with("tearing_disabled", def);
    c.tearing_hand = false;
    c.strength = 20.0f;
    c.tears = Tears::none;
    cases.push_back(c);
  }
  return cases;
}

std::vector<ExtremeCase> other_cases() {
  std::vector<ExtremeCase> cases;
  for (float damping : {0.0f, 1000.0f}) {
    SimDef def = default_scene();
    def.step.damping = damping;
    cases.push_back(with("damping_" + id(static_cast<double>(damping)), def));
  }
  {
    SimDef def = default_scene();
    def.step.damping = 1000.0f;
    def.step.timestep_ns = 100 * kMs;  // exp(-100) is a denormal float
    cases.push_back(with("damping_1000_h_100ms", def));
  }
  for (float margin : {0.0f, 100.0f}) {
    // At 100 px the top row's pins sit outside the walls and the free rows start outside.
    SimDef def = default_scene();
    def.world.margin = margin;
    cases.push_back(with("margin_" + id(static_cast<double>(margin)), def));
  }
  {
    SimDef def = default_scene();
    def.world.bounds = false;
    def.step.gravity = 196.0f * 100.0f;
    cases.push_back(with("bounds_off_g_19600", def));
  }
  for (PinMode pin : {PinMode::bottom, PinMode::top_bottom, PinMode::corners, PinMode::none}) {
    SimDef def = default_scene();
    def.cloth.pin = pin;
    const char* names[] = {"top", "bottom", "top_bottom", "corners", "none"};
    cases.push_back(with(std::string("pin_") + names[static_cast<int>(pin)], def));
  }
  {
    SimDef def = default_scene();
    def.cloth.pin_every = 80;  // rings at columns 0 and 80 only
    cases.push_back(with("pin_every_80", def));
  }
  {
    SimDef def = default_scene();
    def.step.sleep = true;
    def.step.sleep_delay_ns = 0;
    cases.push_back(with("sleep_immediately", def));
  }
  for (float strength : {0.0f, 100.0f}) {
    ExtremeCase c = with("hand_strength_" + id(static_cast<double>(strength)), default_scene());
    c.strength = strength;
    cases.push_back(c);
  }
  for (float radius : {0.0f, 1e4f}) {
    SimDef def = default_scene();
    def.pointer.influence_radius = radius;
    def.pointer.tear_radius = radius;
    cases.push_back(with("pointer_radii_" + id(static_cast<double>(radius)), def));
  }
  // The smooth profile (pointer.profile) at the ends of h, the radii and the hands' strength.
  for (std::int64_t h : {std::int64_t{100'000}, std::int64_t{100'000'000}}) {
    SimDef def = default_scene();
    def.pointer.profile = InfluenceProfile::smooth;
    def.step.timestep_ns = h;
    cases.push_back(with("smooth_h_" + id(static_cast<double>(h) * 1e-6) + "ms", def));
  }
  for (float radius : {0.0f, 1e4f}) {
    SimDef def = default_scene();
    def.pointer.profile = InfluenceProfile::smooth;
    def.pointer.influence_radius = radius;
    cases.push_back(with("smooth_radius_" + id(static_cast<double>(radius)), def));
  }
  {
    SimDef def = default_scene();
    def.pointer.profile = InfluenceProfile::smooth;
    ExtremeCase c = with("smooth_hand_strength_100", def);
    c.strength = 100.0f;
    cases.push_back(c);
  }
  return cases;
}

INSTANTIATE_TEST_SUITE_P(Timestep, Extremes, ::testing::ValuesIn(timestep_cases()), param_name<ExtremeCase>);
INSTANTIATE_TEST_SUITE_P(Iterations, Extremes, ::testing::ValuesIn(iteration_cases()), param_name<ExtremeCase>);
INSTANTIATE_TEST_SUITE_P(Stiffness, Extremes, ::testing::ValuesIn(stiffness_cases()), param_name<ExtremeCase>);
INSTANTIATE_TEST_SUITE_P(Grid, Extremes, ::testing::ValuesIn(grid_cases()), param_name<ExtremeCase>);
INSTANTIATE_TEST_SUITE_P(Gravity, Extremes, ::testing::ValuesIn(gravity_cases()), param_name<ExtremeCase>);
INSTANTIATE_TEST_SUITE_P(Tear, Extremes, ::testing::ValuesIn(tear_cases()), param_name<ExtremeCase>);
INSTANTIATE_TEST_SUITE_P(Other, Extremes, ::testing::ValuesIn(other_cases()), param_name<ExtremeCase>);

// ---- a 10 s frame hitch through the fixed-step clock ----------------------------------

struct HitchCase {
  std::string name;
  std::int64_t timestep_ns;
};

class FrameHitch : public ::testing::TestWithParam<HitchCase> {};

TEST_P(FrameHitch, ExcessIsDroppedAndCountedAndOnlyMaxSubstepsRun) {
  constexpr int kMaxSubsteps = 5;
  constexpr std::int64_t kFrame = 16'666'667;  // 60 Hz
  constexpr std::int64_t kHitch = 10 * kSecond;
  SimDef def = default_scene();
  def.step.timestep_ns = GetParam().timestep_ns;
  const std::int64_t h = def.step.timestep_ns;
  Simulation sim(def, kPointerSlots);
  InlineExecutor exec;
  Invariants inv(sim);
  FixedStepClock clock(h, kMaxSubsteps);

  // A hand sweeps back and forth across the cloth for the whole run, stamped in wall
  // time; like the live server, a sample's sim time is its wall time minus the dropped time.
  const Rect r = rest_rect(def);
  std::vector<PointerSample> hand;
  for (int k = 0; k < 8; ++k) {
    const bool right = k % 2 == 0;
    stroke(hand, 0, k * 2 * kSecond + 1, 2 * kSecond, right ? r.left : r.right, r.at_y(0.5f), right ? r.right : r.left,
           r.at_y(0.5f));
  }
  sort_by_time(hand);
  std::size_t next = 0;
  std::int64_t wall = 0;
  auto frame = [&](std::int64_t length) {
    wall += length;
    while (next < hand.size() && hand[next].time_ns <= wall) {
      PointerSample s = hand[next++];
      s.time_ns -= clock.dropped_ns();
      sim.push(s);
    }
    const int due = clock.advance(length);
    EXPECT_LE(due, kMaxSubsteps);
    return run_checked(sim, exec, inv, due);
  };

  for (std::int64_t t = 0; t < kSecond; t += kFrame) ASSERT_TRUE(frame(kFrame));
  const std::int64_t substeps_before = sim.counters().substeps;
  const std::int64_t dropped_before = clock.dropped_ns();
  const std::int64_t backlog = clock.leftover_ns() + kHitch;
  const std::int64_t due = backlog / h;
  ASSERT_GT(due, kMaxSubsteps) << "the hitch must exceed the cap";

  ASSERT_TRUE(frame(kHitch));
  EXPECT_EQ(sim.counters().substeps - substeps_before, kMaxSubsteps) << "only max_substeps run";
  EXPECT_EQ(clock.dropped_ns() - dropped_before, (due - kMaxSubsteps) * h) << "the excess is dropped exactly";
  EXPECT_EQ(clock.leftover_ns(), backlog % h) << "and not carried";

  for (std::int64_t t = 0; t < kSecond; t += kFrame) ASSERT_TRUE(frame(kFrame));
  // Every nanosecond of wall time is simulated, dropped or left over.
  EXPECT_EQ(sim.counters().substeps * h + clock.dropped_ns() + clock.leftover_ns(), wall);
  EXPECT_EQ(sim.time_ns(), sim.counters().substeps * h);
  EXPECT_GT(sim.counters().samples_applied, 0u);
  EXPECT_TRUE(measure(sim.cloth()).finite);
  EXPECT_GT(measure(sim.cloth()).mean_displacement, 0.0) << "the hand moved the cloth";
}

INSTANTIATE_TEST_SUITE_P(Clock, FrameHitch,
                         ::testing::Values(HitchCase{"h_0_1ms", 100'000}, HitchCase{"h_1ms", kMs},
                                           HitchCase{"h_15ms", 15 * kMs}, HitchCase{"h_16_7ms", 16'666'667},
                                           HitchCase{"h_100ms", 100 * kMs}),
                         param_name<HitchCase>);

// ---- pointers that jump 1e6 px in one sample ------------------------------------------

struct JumpCase {
  std::string name;
  float dx, dy;
  PointerAction action = PointerAction::influence;
  bool bounds = true;
  bool tear = true;
  bool back_and_forth = false;  // teleport out and back at every sample
};

class PointerJumps : public ::testing::TestWithParam<JumpCase> {};

TEST_P(PointerJumps, AJumpOfAMillionPixelsStaysFiniteAndInTheBox) {
  const JumpCase& c = GetParam();
  SimDef def = default_scene();
  def.world.bounds = c.bounds;
  def.tear.enabled = c.tear;
  Simulation sim(def, kPointerSlots);
  InlineExecutor exec;
  const Rect r = rest_rect(def);
  const float cx = r.at_x(0.5f), cy = r.at_y(0.5f);
  std::vector<PointerSample> t;
  stroke(t, 0, 100 * kMs, 200 * kMs, cx, cy, cx, cy, c.action);  // hold still in the middle
  const std::int64_t t_jump = t.back().time_ns + 33'333'333;
  for (int k = 0; k < 20; ++k) {
    const bool out = !c.back_and_forth || k % 2 == 0;
    PointerSample s = t.back();
    s.time_ns = t_jump + k * 33'333'333;
    s.x = out ? cx + c.dx : cx;
    s.y = out ? cy + c.dy : cy;
    t.push_back(s);
  }
  leave(t, 0, t.back().time_ns + 1);
  for (const PointerSample& s : t) sim.push(s);
  const ClothMetrics before = measure(sim.cloth());
  Invariants inv(sim);
  ASSERT_TRUE(run_checked(sim, exec, inv, 300));
  EXPECT_EQ(sim.counters().samples_rejected, 0u);
  const ClothMetrics after = measure(sim.cloth());
  ASSERT_TRUE(after.finite);
  if (c.action == PointerAction::tear) {
    EXPECT_GT(sim.counters().tears_total, 0u) << "the jump's segment cuts through the cloth";
  } else {
    EXPECT_GT(after.mean_displacement, before.mean_displacement + 1.0) << "the jump threw the cloth";
  }
  if (!c.tear) {
    EXPECT_EQ(sim.cloth().links_alive(), sim.cloth().link_count());
  }
}

INSTANTIATE_TEST_SUITE_P(
    Pointer, PointerJumps,
    ::testing::Values(JumpCase{"right", 1e6f, 0.0f}, JumpCase{"left", -1e6f, 0.0f}, JumpCase{"down", 0.0f, 1e6f},
                      JumpCase{"up", 0.0f, -1e6f}, JumpCase{"diagonal", 1e6f, 1e6f},
                      JumpCase{"back_and_forth", 1e6f, -1e6f, PointerAction::influence, true, true, true},
                      JumpCase{"tearing", 1e6f, 0.0f, PointerAction::tear},
                      JumpCase{"tearing_back_and_forth", -1e6f, 1e6f, PointerAction::tear, true, true, true},
                      JumpCase{"right_bounds_off", 1e6f, 0.0f, PointerAction::influence, false, true},
                      JumpCase{"down_bounds_off_tearing_off", 0.0f, 1e6f, PointerAction::influence, false, false},
                      JumpCase{"back_and_forth_bounds_off_tearing_off", 1e6f, 1e6f, PointerAction::influence, false,
                               false, true},
                      JumpCase{"right_tearing_off", 1e6f, 0.0f, PointerAction::influence, true, false}),
    param_name<JumpCase>);

// ---- non-finite pointer samples never reach the sim -----------------------------------

struct BadSampleCase {
  std::string name;
  float x, y, strength;  // NaN in place of a value means "keep the stroke's value"
};

class NonFiniteSamples : public ::testing::TestWithParam<BadSampleCase> {};

// A hand's stroke through the middle of the cloth, optionally with its coordinates or
// strength replaced.
std::vector<PointerSample> poisoned_stroke(std::uint32_t source, const BadSampleCase* bad) {
  const SimDef def = default_scene();
  const Rect r = rest_rect(def);
  std::vector<PointerSample> t;
  stroke(t, source, 300 * kMs, 1 * kSecond, r.at_x(0.2f), r.at_y(0.6f), r.at_x(0.8f), r.at_y(0.3f));
  if (bad) {
    for (PointerSample& s : t) {
      s.x = bad->x;
      s.y = bad->y;
      s.strength = bad->strength;
    }
  }
  return t;
}

TEST_P(NonFiniteSamples, AreRejectedAndCountedAndChangeNothing) {
  const BadSampleCase& bad = GetParam();
  // The reference: one good hand. The poisoned run: the same hand plus a second source
  // sending the same kind of stroke with non-finite values.
  std::vector<PointerSample> good = testing::sweep(0, 0, 1500 * kMs, 150.0f, 140.0f, 500.0f);
  const std::vector<PointerSample> poison = poisoned_stroke(1, &bad);
  // The poisoned values also come from the good hand's own source, mid-stroke.
  std::vector<PointerSample> own = poisoned_stroke(0, &bad);
  for (PointerSample& s : own) s.time_ns += 16 * kMs;

  Simulation reference(default_scene(), kPointerSlots);
  Simulation poisoned(default_scene(), kPointerSlots);
  InlineExecutor exec;
  for (const PointerSample& s : good) reference.push(s);
  std::vector<PointerSample> all = good;
  all.insert(all.end(), poison.begin(), poison.end());
  all.insert(all.end(), own.begin(), own.end());
  sort_by_time(all);
  for (const PointerSample& s : all) poisoned.push(s);
  // Rejected on push, before the sim ever sees them.
  EXPECT_EQ(poisoned.counters().samples_rejected, poison.size() + own.size());

  Invariants inv(poisoned);
  ASSERT_TRUE(run_checked(poisoned, exec, inv, 200));
  for (int i = 0; i < 200; ++i) reference.substep(exec);
  EXPECT_EQ(poisoned.counters().samples_rejected, poison.size() + own.size());
  EXPECT_EQ(poisoned.counters().samples_applied, reference.counters().samples_applied);
  EXPECT_EQ(state_hash(poisoned.cloth()), state_hash(reference.cloth())) << "the state is unchanged";
  EXPECT_EQ(poisoned.pointers().tracks()[1].active, false) << "the poisoned source never became active";

  // The control: the same stroke with finite values does change the state.
  Simulation control(default_scene(), kPointerSlots);
  std::vector<PointerSample> finite = good;
  const std::vector<PointerSample> clean = poisoned_stroke(1, nullptr);
  finite.insert(finite.end(), clean.begin(), clean.end());
  sort_by_time(finite);
  for (const PointerSample& s : finite) control.push(s);
  for (int i = 0; i < 200; ++i) control.substep(exec);
  EXPECT_EQ(control.counters().samples_rejected, 0u);
  EXPECT_NE(state_hash(control.cloth()), state_hash(reference.cloth()));
}

INSTANTIATE_TEST_SUITE_P(Pointer, NonFiniteSamples,
                         ::testing::Values(BadSampleCase{"x_nan", kNaN, 100.0f, 1.0f},
                                           BadSampleCase{"y_nan", 300.0f, kNaN, 1.0f},
                                           BadSampleCase{"both_nan", kNaN, kNaN, 1.0f},
                                           BadSampleCase{"x_plus_inf", kInf, 100.0f, 1.0f},
                                           BadSampleCase{"x_minus_inf", -kInf, 100.0f, 1.0f},
                                           BadSampleCase{"y_plus_inf", 300.0f, kInf, 1.0f},
                                           BadSampleCase{"y_minus_inf", 300.0f, -kInf, 1.0f},
                                           BadSampleCase{"nan_and_inf", kNaN, -kInf, 1.0f},
                                           BadSampleCase{"strength_nan", 300.0f, 100.0f, kNaN},
                                           BadSampleCase{"strength_inf", 300.0f, 100.0f, kInf}),
                         param_name<BadSampleCase>);

// ---- a cloth with every particle pinned -----------------------------------------------

struct AllPinnedCase {
  std::string name;
  int columns, rows;
  PinMode pin;
  bool tearing = false;  // also cut the links with a tearing pointer
};

class AllPinned : public ::testing::TestWithParam<AllPinnedCase> {};

TEST_P(AllPinned, NothingMovesAtAllBitwise) {
  const AllPinnedCase& c = GetParam();
  SimDef def = grid_scene(c.columns, c.rows);
  def.cloth.pin = c.pin;
  def.step.gravity = 196.0f * 100.0f;
  Simulation sim(def, kPointerSlots);
  InlineExecutor exec;
  ASSERT_EQ(sim.cloth().pinned_count(), sim.cloth().particle_count()) << "every particle is pinned";
  const Rect r = rest_rect(def);
  std::vector<PointerSample> t;
  // Pushing hands, strong and fast, and one that jumps a million pixels.
  stroke(t, 0, 0, 1 * kSecond, r.left - 20.0f, r.at_y(0.5f), r.right + 20.0f, r.at_y(0.5f), PointerAction::influence,
         100.0f);
  stroke(t, 1, 200 * kMs, 100 * kMs, r.right, r.top, r.left, r.bottom);
  stroke(t, 2, 500 * kMs, 34 * kMs, r.at_x(0.5f), r.at_y(0.5f), r.at_x(0.5f) + 1e6f, r.at_y(0.5f) + 1e6f);
  if (c.tearing) {
    stroke(t, 3, 1200 * kMs, 500 * kMs, r.left - 10.0f, r.at_y(0.5f), r.right + 10.0f, r.at_y(0.5f),
           PointerAction::tear);
  }
  sort_by_time(t);
  for (const PointerSample& s : t) sim.push(s);
  const Cloth start = sim.cloth();
  const std::uint64_t start_hash = state_hash(sim.cloth());
  Invariants inv(sim);
  ASSERT_TRUE(run_checked(sim, exec, inv, 200));
  const Cloth& now = sim.cloth();
  for (std::size_t i = 0; i < now.particle_count(); ++i) {
    ASSERT_EQ(bits(now.x[i]), bits(start.x[i])) << where(now, i);
    ASSERT_EQ(bits(now.y[i]), bits(start.y[i])) << where(now, i);
    ASSERT_EQ(bits(now.prev_x[i]), bits(start.prev_x[i])) << where(now, i);
    ASSERT_EQ(bits(now.prev_y[i]), bits(start.prev_y[i])) << where(now, i);
  }
  EXPECT_GT(sim.counters().samples_applied, 0u);
  if (c.tearing) {
    EXPECT_GT(sim.counters().tears_total, 0u) << "the tearing hand cuts links even of a pinned cloth";
  } else {
    EXPECT_EQ(state_hash(now), start_hash) << "nothing changed, links included";
    EXPECT_EQ(sim.counters().tears_total, 0u);
  }
}

INSTANTIATE_TEST_SUITE_P(Pins, AllPinned,
                         ::testing::Values(AllPinnedCase{"top_bottom_81x2", 81, 2, PinMode::top_bottom},
                                           AllPinnedCase{"top_bottom_2x2", 2, 2, PinMode::top_bottom},
                                           AllPinnedCase{"top_bottom_3x2", 3, 2, PinMode::top_bottom},
                                           AllPinnedCase{"corners_2x2", 2, 2, PinMode::corners},
                                           AllPinnedCase{"top_bottom_4096x2", 4096, 2, PinMode::top_bottom},
                                           AllPinnedCase{"top_bottom_81x2_torn", 81, 2, PinMode::top_bottom, true},
                                           AllPinnedCase{"corners_2x2_torn", 2, 2, PinMode::corners, true}),
                         param_name<AllPinnedCase>);

// ---- a cloth with every link torn -----------------------------------------------------

enum class TearBy { raster, huge_tear_radius, tiny_distance_and_flicks };

struct AllTornCase {
  std::string name;
  TearBy by;
  PinMode pin = PinMode::top;
  int columns = 81, rows = 57;
};

class AllTorn : public ::testing::TestWithParam<AllTornCase> {};

TEST_P(AllTorn, ParticlesFallFreelyAndStayInTheBox) {
  const AllTornCase& c = GetParam();
  SimDef def = grid_scene(c.columns, c.rows);
  def.cloth.pin = c.pin;
  const Rect r = rest_rect(def);
  std::vector<PointerSample> t;
  std::int64_t torn_by = 0;  // sim time by which every link is torn
  switch (c.by) {
    case TearBy::raster: {
      // A tearing hand scans every row, left to right, like a visitor scribbling. It
      // leaves after each row, once its motion is delivered, and re-enters at the start
      // of the next: moving back while still on would cut the corner, because a sample
      // that arrives before the previous motion is delivered redirects the pointer from
      // where it acts then (pointer.hpp).
      const float step = def.pointer.tear_radius;  // rows of cuts closer than the radius
      std::int64_t t0 = 0;
      for (float y = r.top - step; y <= r.bottom + 2.0f * step; y += step) {
        stroke(t, 0, t0, 200 * kMs, r.left - 20.0f, y, r.right + 20.0f, y, PointerAction::tear);
        leave(t, 0, t0 + 250 * kMs);
        t0 += 300 * kMs;
      }
      torn_by = t0 + 100 * kMs;
      break;
    }
    case TearBy::huge_tear_radius:
      // One touch of a tearing pointer whose radius covers the whole cloth.
      def.pointer.tear_radius = 1e4f;
      stroke(t, 0, 0, 0, r.at_x(0.5f), r.at_y(0.5f), r.at_x(0.5f), r.at_y(0.5f), PointerAction::tear);
      leave(t, 0, 1);
      torn_by = 100 * kMs;
      break;
    case TearBy::tiny_distance_and_flicks: {
      // Links break on the slightest stretch. The unpinned cloth falls; its impact on the
      // floor breaks every vertical link, and leaves the rows lying in strips at their
      // rest x. Once the bouncing has died down (10 s), a fine-tipped hand flicks down
      // through every other column of the pile, which breaks the horizontal links on
      // both sides of that column.
      def.tear.distance = def.cloth.spacing * 1.0001f;
      def.pointer.influence_radius = 1.0f;
      const float floor = def.world.height - def.world.margin;
      std::int64_t t0 = 10 * kSecond;
      for (int col = 0; col < def.cloth.columns; col += 2) {
        const float x = r.left + static_cast<float>(col) * def.cloth.spacing;
        stroke(t, 0, t0, 34 * kMs, x, floor - 20.0f, x, floor + 20.0f);
        leave(t, 0, t0 + 100 * kMs);
        t0 += 200 * kMs;
      }
      torn_by = t0 + 500 * kMs;
      break;
    }
  }
  sort_by_time(t);
  Simulation sim(def, kPointerSlots);
  for (const PointerSample& s : t) sim.push(s);
  InlineExecutor exec;
  Invariants inv(sim);
  const std::int64_t h = def.step.timestep_ns;
  // The tearing hand cuts a weightless cloth, or the cut rows would fall out of its way.
  if (c.by == TearBy::raster) sim.set_gravity_enabled(false);
  ASSERT_TRUE(run_checked(sim, exec, inv, torn_by / h + 1));
  sim.set_gravity_enabled(true);

  // Every link of the cloth is gone, each counted once.
  const Cloth& cloth = sim.cloth();
  ASSERT_EQ(cloth.links_alive(), 0u);
  EXPECT_EQ(sim.counters().tears_total, cloth.link_count());

  // From now on each free particle is on its own: it keeps its velocity, damped, and
  // gains gravity's g·h² each substep, unless a wall reflects it.
  const StepConstants k = StepConstants::from(def);
  for (int n = 0; n < 400; ++n) {
    const std::vector<float> x = cloth.x, y = cloth.y, px = cloth.prev_x, py = cloth.prev_y;
    ASSERT_TRUE(run_checked(sim, exec, inv, 1));
    for (std::size_t i = 0; i < cloth.particle_count(); ++i) {
      if (cloth.inv_mass[i] == 0.0f) continue;
      const float nx = x[i] + (x[i] - px[i]) * k.damping_factor;
      const float ny = y[i] + (y[i] - py[i]) * k.damping_factor + k.gravity_h2;
      // Near a wall the reflection takes over. Not bitwise: this file is not built with
      // -ffp-contract=off, so the compiler may fuse the expression above.
      constexpr float kNear = 1e-2f;
      if (nx < k.lo_x + kNear || nx > k.hi_x - kNear || ny < k.lo_y + kNear || ny > k.hi_y - kNear) continue;
      ASSERT_NEAR(cloth.x[i], nx, 1e-3f) << where(cloth, i) << " substep " << n;
      ASSERT_NEAR(cloth.y[i], ny, 1e-3f) << where(cloth, i) << " substep " << n;
    }
  }
  // And they fell: the lowest free particle reached the floor.
  float lowest = -kInf;
  for (std::size_t i = 0; i < cloth.particle_count(); ++i) {
    if (cloth.inv_mass[i] != 0.0f) lowest = std::max(lowest, cloth.y[i]);
  }
  EXPECT_GT(lowest, k.hi_y - 2.0f * def.cloth.spacing);
}

INSTANTIATE_TEST_SUITE_P(
    Tears, AllTorn,
    ::testing::Values(AllTornCase{"tearing_hand_raster", TearBy::raster},
                      AllTornCase{"tearing_hand_raster_nothing_pinned", TearBy::raster, PinMode::none},
                      AllTornCase{"tear_radius_covers_the_cloth", TearBy::huge_tear_radius},
                      AllTornCase{"tear_radius_covers_2x2", TearBy::huge_tear_radius, PinMode::none, 2, 2},
                      AllTornCase{"tiny_tear_distance_and_flicks", TearBy::tiny_distance_and_flicks, PinMode::none}),
    param_name<AllTornCase>);

// ---- zero-length links ----------------------------------------------------------------

enum class Stack {
  all_free_on_one_point,   // every free particle on the cloth's centre
  right_neighbour,         // particle (r, 2k+1) on (r, 2k): horizontal links of length 0
  free_row_on_pinned_row,  // row 1 on the pinned row 0: the weighted kernel's d = 0
  column_on_its_pin,       // each column folded onto its top particle
  block,                   // a block in the middle, as CoincidentParticlesNeverProduceNaN
};

struct ZeroLengthCase {
  std::string name;
  Stack stack;
  SimDef def = default_scene();
  bool keep_velocity = false;  // leave the previous positions where they were
  bool hands = false;          // a pushing and a tearing hand over the stack
  int parts = 1;
  std::int64_t substeps = 300;
};

class ZeroLengthLinks : public ::testing::TestWithParam<ZeroLengthCase> {};

// Moves free particle `i` onto (x, y); the previous position follows unless asked not to.
void place(Cloth& c, std::size_t i, float x, float y, bool keep_velocity) {
  if (c.inv_mass[i] == 0.0f) return;
  c.x[i] = x;
  c.y[i] = y;
  if (!keep_velocity) {
    c.prev_x[i] = x;
    c.prev_y[i] = y;
  }
}

std::size_t zero_length_live_links(const Cloth& c) {
  std::size_t n = 0;
  auto same = [&](std::size_t a, std::size_t b) { return c.x[a] == c.x[b] && c.y[a] == c.y[b]; };
  for (int r = 0; r < c.rows(); ++r) {
    for (int col = 0; col + 1 < c.columns(); ++col) {
      n += c.horizontal_alive[c.horizontal_link_slot(r, col)] != 0.0f && same(c.slot(r, col), c.slot(r, col + 1));
    }
  }
  for (int r = 0; r + 1 < c.rows(); ++r) {
    for (int col = 0; col < c.columns(); ++col) {
      n += c.vertical_alive[c.vertical_link_slot(r, col)] != 0.0f && same(c.slot(r, col), c.slot(r + 1, col));
    }
  }
  return n;
}

TEST_P(ZeroLengthLinks, NeverProduceNaN) {
  const ZeroLengthCase& z = GetParam();
  Simulation sim(z.def, kPointerSlots);
  const auto exec = make_executor(z.parts);
  // The stages are the only writers of the arrays; a test may write them to force d = 0.
  Cloth& c = const_cast<Cloth&>(sim.cloth());
  const Rect r = rest_rect(z.def);
  for (int row = 0; row < c.rows(); ++row) {
    for (int col = 0; col < c.columns(); ++col) {
      const std::size_t i = c.slot(row, col);
      switch (z.stack) {
        case Stack::all_free_on_one_point:
          place(c, i, r.at_x(0.5f), r.at_y(0.5f), z.keep_velocity);
          break;
        case Stack::right_neighbour:
          if (col % 2 == 1) place(c, i, c.x[c.slot(row, col - 1)], c.y[c.slot(row, col - 1)], z.keep_velocity);
          break;
        case Stack::free_row_on_pinned_row:
          if (row == 1) place(c, i, c.x[c.slot(0, col)], c.y[c.slot(0, col)], z.keep_velocity);
          break;
        case Stack::column_on_its_pin:
          place(c, i, c.x[c.slot(0, col)], c.y[c.slot(0, col)], z.keep_velocity);
          break;
        case Stack::block:
          if (row >= c.rows() / 4 && row < c.rows() / 2 && col >= c.columns() / 8 && col < c.columns() / 2) {
            place(c, i, r.at_x(0.4f), r.at_y(0.4f), z.keep_velocity);
          }
          break;
      }
    }
  }
  const std::size_t zero = zero_length_live_links(c);
  ASSERT_GT(zero, 0u) << "the stacking must create links of length 0";
  if (z.hands) {
    std::vector<PointerSample> t;
    stroke(t, 0, 50 * kMs, 600 * kMs, r.left, r.at_y(0.4f), r.right, r.at_y(0.45f));
    stroke(t, 1, 300 * kMs, 600 * kMs, r.at_x(0.3f), r.top, r.at_x(0.6f), r.bottom, PointerAction::tear);
    sort_by_time(t);
    for (const PointerSample& s : t) sim.push(s);
  }
  Invariants inv(sim);
  ASSERT_TRUE(run_checked(sim, *exec, inv, z.substeps)) << zero << " links started at length 0";
  EXPECT_TRUE(measure(sim.cloth()).finite);
}

std::vector<ZeroLengthCase> zero_length_cases() {
  std::vector<ZeroLengthCase> cases;
  SimDef still = default_scene();
  still.step.gravity_enabled = false;  // nothing pulls the stack apart: d stays 0
  for (Stack stack : {Stack::all_free_on_one_point, Stack::right_neighbour, Stack::free_row_on_pinned_row,
                      Stack::column_on_its_pin, Stack::block}) {
    const char* names[] = {"all_free_on_one_point", "right_neighbour", "free_row_on_pinned_row", "column_on_its_pin",
                           "block"};
    const std::string name = names[static_cast<int>(stack)];
    cases.push_back(ZeroLengthCase{name, stack});
    cases.push_back(ZeroLengthCase{name + "_no_gravity", stack, still});
    ZeroLengthCase moving{name + "_moving", stack};
    moving.keep_velocity = true;
    cases.push_back(moving);
    ZeroLengthCase touched{name + "_with_hands", stack};
    touched.hands = true;
    cases.push_back(touched);
  }
  {
    SimDef def = default_scene();
    def.cloth.stiffness = 0.01f;
    def.step.iterations = 1;
    def.step.timestep_ns = 100 * kMs;
    cases.push_back(ZeroLengthCase{"all_free_on_one_point_soft_h_100ms", Stack::all_free_on_one_point, def});
  }
  {
    SimDef def = default_scene();
    def.step.iterations = 200;
    def.tear.distance = kInf;
    cases.push_back(ZeroLengthCase{"all_free_on_one_point_K_200_never_tears", Stack::all_free_on_one_point, def});
    cases.back().substeps = 100;
  }
  {
    SimDef def = default_scene();
    def.cloth.pin = PinMode::none;
    def.step.gravity_enabled = false;
    cases.push_back(ZeroLengthCase{"whole_unpinned_cloth_on_one_point", Stack::all_free_on_one_point, def});
  }
  {
    // 200×200 relaxes with the one-task wavefront; split, with the set-by-set path.
    SimDef def = grid_scene(200, 200);
    def.step.gravity_enabled = false;
    cases.push_back(ZeroLengthCase{"block_200x200_wavefront", Stack::block, def});
    cases.back().substeps = 40;
    cases.push_back(ZeroLengthCase{"block_200x200_3tasks", Stack::block, def});
    cases.back().substeps = 40;
    cases.back().parts = 3;
  }
  {
    SimDef def = grid_scene(2, 2);
    def.cloth.pin = PinMode::none;
    def.step.gravity_enabled = false;
    cases.push_back(ZeroLengthCase{"grid_2x2_on_one_point", Stack::all_free_on_one_point, def});
  }
  return cases;
}

INSTANTIATE_TEST_SUITE_P(Links, ZeroLengthLinks, ::testing::ValuesIn(zero_length_cases()), param_name<ZeroLengthCase>);

// ---- a one-hour soak ------------------------------------------------------------------

// 30 s of two visitors: two hands tracing slow loops over the cloth (Lissajous figures at
// 150 to 400 px/s), entering and leaving, a fast flick (about 3500 px/s) and a short
// mouse cut, starting at `t0`.
std::vector<PointerSample> visitors_30s(const SimDef& def, std::int64_t t0) {
  const Rect r = rest_rect(def);
  const float cx = r.at_x(0.5f), cy = r.at_y(0.5f);
  constexpr double kTwoPi = 6.283185307179586;
  std::vector<PointerSample> t;
  auto trace = [&](std::uint32_t source, std::int64_t from, std::int64_t to, auto&& at) {
    for (std::int64_t s = from; s <= to; s += 33'333'333) {
      const double sec = static_cast<double>(s) * 1e-9;
      PointerSample p;
      p.source = source;
      p.time_ns = t0 + s;
      const auto [x, y] = at(sec);
      p.x = static_cast<float>(x);
      p.y = static_cast<float>(y);
      t.push_back(p);
    }
    leave(t, source, t0 + to + 1);
  };
  trace(0, 1 * kSecond, 21 * kSecond, [&](double s) {
    return std::pair{cx + 170.0 * std::sin(kTwoPi * s / 7.0), cy + 90.0 * std::sin(kTwoPi * s / 5.0 + 0.7)};
  });
  trace(1, 4 * kSecond, 27 * kSecond, [&](double s) {
    return std::pair{cx + 150.0 * std::sin(kTwoPi * s / 4.3 + 2.0),
                     r.top + 60.0 + 100.0 * (1.0 + std::sin(kTwoPi * s / 9.0))};
  });
  stroke(t, 2, t0 + 12 * kSecond, 120 * kMs, r.left, r.at_y(0.8f), r.right, r.at_y(0.7f));
  leave(t, 2, t0 + 12 * kSecond + 120 * kMs + 1);
  stroke(t, 3, t0 + 25 * kSecond, 500 * kMs, r.at_x(0.7f), r.at_y(0.2f), r.at_x(0.75f), r.at_y(0.5f),
         PointerAction::tear);
  leave(t, 3, t0 + 25 * kSecond + 500 * kMs + 1);
  sort_by_time(t);
  return t;
}

TEST(Soak, AnHourOfVisitorsStaysFiniteAndBounded) {
#if CURTAIN_TEST_SANITIZED
  GTEST_SKIP() << "the one-hour soak is skipped under the sanitizers (too slow there)";
#endif
#ifndef NDEBUG
  GTEST_SKIP() << "the one-hour soak runs only in Release builds (NDEBUG defined)";
#endif
  const SimDef def = default_scene();
  constexpr std::int64_t kLoop = 30 * kSecond;
  constexpr std::int64_t kHour = 3600 * kSecond;
  // The auto-reset (reset.torn_fraction), set stricter than its default 0.5 so the soak
  // exercises restarts: the session's cut and flicks tear a few percent per loop.
  constexpr double kResetFraction = 0.05;
  Simulation sim(def, kPointerSlots);
  InlineExecutor exec;
  Invariants inv(sim);
  const double wall_lo = def.world.margin, wall_hi_x = def.world.width - def.world.margin,
               wall_hi_y = def.world.height - def.world.margin;
  const double diagonal = std::hypot(static_cast<double>(def.world.width), def.world.height);
  std::int64_t restarts = 0;
  double max_mean_displacement = 0.0, max_speed = 0.0;
  std::uint64_t tears = 0;
  for (std::int64_t loop = 0; loop * kLoop < kHour; ++loop) {
    for (const PointerSample& s : visitors_30s(def, loop * kLoop)) sim.push(s);
    const std::int64_t end = (loop + 1) * kLoop;
    while (sim.time_ns() < end) {
      ASSERT_TRUE(run_checked(sim, exec, inv, 1)) << "loop " << loop;
      if (sim.counters().substeps % 50 == 0) {
        const ClothMetrics m = measure(sim.cloth());
        ASSERT_TRUE(m.finite) << "at " << static_cast<double>(sim.time_ns()) * 1e-9 << " s";
        ASSERT_GE(m.bbox[0], wall_lo);
        ASSERT_GE(m.bbox[1], wall_lo);
        ASSERT_LE(m.bbox[2], wall_hi_x);
        ASSERT_LE(m.bbox[3], wall_hi_y);
        ASSERT_LT(m.mean_displacement, 0.5 * diagonal) << "at " << static_cast<double>(sim.time_ns()) * 1e-9 << " s";
        max_mean_displacement = std::max(max_mean_displacement, m.mean_displacement);
        const Cloth& c = sim.cloth();
        for (std::size_t i = 0; i < c.particle_count(); ++i) {
          max_speed = std::max(max_speed, std::hypot(static_cast<double>(c.x[i]) - c.prev_x[i],
                                                     static_cast<double>(c.y[i]) - c.prev_y[i]));
        }
      }
      const Cloth& c = sim.cloth();
      if (static_cast<double>(sim.links_torn()) > kResetFraction * static_cast<double>(c.link_count())) {
        tears += sim.links_torn();
        sim.restart();
        inv.restarted(sim);
        ++restarts;
      }
    }
  }
  tears += sim.links_torn();
  EXPECT_EQ(sim.time_ns(), kHour);
  EXPECT_EQ(sim.counters().substeps, kHour / def.step.timestep_ns);
  EXPECT_EQ(sim.counters().restarts, restarts);
  EXPECT_EQ(sim.counters().tears_total, tears) << "every tear of every cloth counted once";
  EXPECT_GT(tears, 0u) << "the visitors must have torn the cloth";
  EXPECT_GT(restarts, 0) << "and torn it enough for the auto-reset";
  EXPECT_EQ(sim.counters().samples_rejected, 0u);
  // Bounded motion: nothing moves faster than the fastest hand by more than a margin
  // (the flick is about 3500 px/s, 53 px per 15 ms substep).
  EXPECT_LT(max_speed, 200.0) << "px per substep";
  std::printf("soak: %lld restarts, %llu tears, max mean displacement %.1f px, max speed %.1f px/substep\n",
              static_cast<long long>(restarts), static_cast<unsigned long long>(tears), max_mean_displacement,
              max_speed);
}

}  // namespace
}  // namespace curtain::sim
