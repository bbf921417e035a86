// The sim's invariant checks (server/sim/include/curtain/sim/assert.hpp). The checkers,
// which say what is wrong, run in every build on input broken by hand; the death tests
// show each kind of check stopping the process in a build with the checks
// (CURTAIN_SIM_ASSERTS, on in Debug and the sanitizer builds) and are skipped where the
// checks are compiled out.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <ostream>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "curtain/sim/assert.hpp"
#include "curtain/sim/fixed_step.hpp"
#include "curtain/sim/simulation.hpp"
#include "curtain/sim/step.hpp"
#include "kernels.hpp"
#include "step_checks.hpp"
#include "tests/sim/scene.hpp"

namespace curtain::sim::testing {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

// ---- the defs ---------------------------------------------------------------------------

TEST(DefProblem, TheDefaultsAndTheLimitsOfEveryRangeHaveNone) {
  EXPECT_EQ(SimDef{}.problem(), "");
  EXPECT_EQ(default_scene().problem(), "");
  SimDef limits;
  limits.cloth.columns = 4096;
  limits.cloth.rows = 2;
  limits.cloth.spacing = 1000.0f;
  limits.cloth.stiffness = 1.0f;
  limits.tear.distance = kInf;  // never tears
  limits.step.timestep_ns = 100'000;
  limits.step.threads = 64;
  limits.step.simd = SimdTarget::sve2;  // a value of the enum, whatever this CPU runs
  limits.pointer.timeout_ns = 3'600'000'000'000;
  limits.pointer.profile = InfluenceProfile::smooth;  // the last of its values
  limits.cloth.pin = PinMode::top_floor;              // the last of its values
  limits.step.sleep_delay_ns = 86'400'000'000'000;
  EXPECT_EQ(limits.problem(), "");
  SimDef lower;
  lower.cloth.columns = 2;
  lower.cloth.pin_every = 1;
  lower.cloth.top = 0.0f;
  lower.world.width = 1.0f;
  lower.world.margin = 0.0f;
  lower.step.timestep_ns = 100'000'000;
  lower.step.iterations = 1;
  lower.step.threads = 1;
  lower.step.max_substeps = 1;
  lower.step.sleep_delay_ns = 0;
  lower.pointer.timeout_ns = 1'000'000;
  lower.pointer.force_scale = 0.0f;
  EXPECT_EQ(lower.problem(), "");
}

struct DefCase {
  std::string name;
  std::function<void(SimDef&)> spoil;
  std::string problem;
};

void PrintTo(const DefCase& c, std::ostream* os) { *os << c.name; }

class DefProblems : public ::testing::TestWithParam<DefCase> {};

TEST_P(DefProblems, NameTheFieldAndItsRange) {
  SimDef def;
  GetParam().spoil(def);
  EXPECT_EQ(def.problem(), GetParam().problem);
}

INSTANTIATE_TEST_SUITE_P(
    Fields, DefProblems,
    ::testing::Values(
        DefCase{"columns_1", [](SimDef& d) { d.cloth.columns = 1; }, "cloth.columns = 1 is outside [2, 4096]"},
        DefCase{"rows_5000", [](SimDef& d) { d.cloth.rows = 5000; }, "cloth.rows = 5000 is outside [2, 4096]"},
        DefCase{"spacing_0", [](SimDef& d) { d.cloth.spacing = 0.0f; }, "cloth.spacing = 0 is outside (0, 1000]"},
        DefCase{"spacing_nan", [](SimDef& d) { d.cloth.spacing = kNaN; }, "cloth.spacing = nan is outside (0, 1000]"},
        DefCase{"pin_unknown", [](SimDef& d) { d.cloth.pin = static_cast<PinMode>(99); },
                "cloth.pin = 99 is not one of its values"},
        DefCase{"pin_every_0", [](SimDef& d) { d.cloth.pin_every = 0; }, "cloth.pin_every = 0 is outside [1, 4096]"},
        DefCase{"stiffness_1_5", [](SimDef& d) { d.cloth.stiffness = 1.5f; },
                "cloth.stiffness = 1.5 is outside (0, 1]"},
        DefCase{"top_negative", [](SimDef& d) { d.cloth.top = -1.0f; }, "cloth.top = -1 is outside [0, 1000000]"},
        DefCase{"width_0", [](SimDef& d) { d.world.width = 0.0f; }, "world.width = 0 is outside [1, 1000000]"},
        DefCase{"margin_inf", [](SimDef& d) { d.world.margin = kInf; }, "world.margin = inf is outside [0, 100]"},
        DefCase{"tear_distance_0", [](SimDef& d) { d.tear.distance = 0.0f; }, "tear.distance = 0 is outside (0, inf]"},
        DefCase{"influence_radius_negative", [](SimDef& d) { d.pointer.influence_radius = -1.0f; },
                "pointer.influence_radius = -1 is outside [0, 10000]"},
        DefCase{"force_scale_1000", [](SimDef& d) { d.pointer.force_scale = 1000.0f; },
                "pointer.force_scale = 1000 is outside [0, 100]"},
        DefCase{"timeout_0", [](SimDef& d) { d.pointer.timeout_ns = 0; },
                "pointer.timeout_ns = 0 is outside [1000000, 3600000000000] ns"},
        DefCase{"profile_unknown", [](SimDef& d) { d.pointer.profile = static_cast<InfluenceProfile>(2); },
                "pointer.profile = 2 is not one of its values"},
        DefCase{"timestep_0", [](SimDef& d) { d.step.timestep_ns = 0; },
                "step.timestep_ns = 0 is outside [100000, 100000000] ns"},
        DefCase{"iterations_0", [](SimDef& d) { d.step.iterations = 0; }, "step.iterations = 0 is outside [1, 1000]"},
        DefCase{"gravity_nan", [](SimDef& d) { d.step.gravity = kNaN; },
                "step.gravity = nan is outside [-1000000, 1000000]"},
        DefCase{"damping_negative", [](SimDef& d) { d.step.damping = -0.5f; },
                "step.damping = -0.5 is outside [0, 1000]"},
        DefCase{"sleep_delay_negative", [](SimDef& d) { d.step.sleep_delay_ns = -1; },
                "step.sleep_delay_ns = -1 is outside [0, 86400000000000] ns"},
        DefCase{"max_substeps_0", [](SimDef& d) { d.step.max_substeps = 0; },
                "step.max_substeps = 0 is outside [1, 1000]"},
        DefCase{"threads_65", [](SimDef& d) { d.step.threads = 65; }, "step.threads = 65 is outside [1, 64]"},
        DefCase{"threads_negative", [](SimDef& d) { d.step.threads = -1; }, "step.threads = -1 is outside [1, 64]"},
        DefCase{"height_0", [](SimDef& d) { d.world.height = 0.0f; }, "world.height = 0 is outside [1, 1000000]"},
        DefCase{"tear_radius_over", [](SimDef& d) { d.pointer.tear_radius = 10001.0f; },
                "pointer.tear_radius = 10001 is outside [0, 10000]"},
        DefCase{"sleep_speed_negative", [](SimDef& d) { d.step.sleep_speed = -1.0f; },
                "step.sleep_speed = -1 is outside [0, 1000]"},
        DefCase{"sleep_delay_over", [](SimDef& d) { d.step.sleep_delay_ns = 86'400'000'000'001; },
                "step.sleep_delay_ns = 86400000000001 is outside [0, 86400000000000] ns"},
        DefCase{"timestep_over", [](SimDef& d) { d.step.timestep_ns = 100'000'001; },
                "step.timestep_ns = 100000001 is outside [100000, 100000000] ns"},
        DefCase{"simd_unknown", [](SimDef& d) { d.step.simd = static_cast<SimdTarget>(42); },
                "step.simd = 42 is not one of its values"}),
    [](const ::testing::TestParamInfo<DefCase>& param) { return param.param.name; });

TEST(DefProblem, EachDefNamesItsOwnFields) {
  ClothDef cloth;
  cloth.spacing = -2.0f;
  EXPECT_EQ(cloth.problem(), "spacing = -2 is outside (0, 1000]");
  StepDef step;
  step.iterations = 1001;
  EXPECT_EQ(step.problem(), "iterations = 1001 is outside [1, 1000]");
  SimDef both;
  both.cloth.columns = 0;
  both.step.iterations = 0;
  EXPECT_EQ(both.problem(), "cloth.columns = 0 is outside [2, 4096]") << "the first problem";
}

// ---- the cloth ------------------------------------------------------------------------

TEST(ClothProblem, NoneForEveryPinModeAndGridShape) {
  const PinMode pins[] = {PinMode::top,  PinMode::bottom, PinMode::top_bottom, PinMode::corners,
                          PinMode::none, PinMode::floor,  PinMode::top_floor};
  const std::pair<int, int> grids[] = {{2, 2}, {2, 3}, {3, 2}, {3, 3}, {4, 5}, {5, 4}, {81, 57}, {130, 7}};
  for (const PinMode pin : pins) {
    for (const auto& [columns, rows] : grids) {
      for (const int every : {1, 3}) {
        ClothDef def;
        def.columns = columns;
        def.rows = rows;
        def.pin = pin;
        def.pin_every = every;
        const Cloth cloth(def, WorldDef{}, 0.01f);
        EXPECT_EQ(cloth.problem(), "") << static_cast<int>(pin) << " " << columns << "x" << rows << " every " << every;
      }
    }
  }
}

Cloth default_cloth(PinMode pin = PinMode::top) {
  ClothDef def;
  def.pin = pin;
  return Cloth(def, WorldDef{}, 0.01f);
}

TEST(ClothProblem, NamesWhatWasBroken) {
  auto broken = [](PinMode pin, const std::function<void(Cloth&)>& spoil) {
    Cloth c = default_cloth(pin);
    spoil(c);
    return c.problem();
  };
  EXPECT_EQ(broken(PinMode::top, [](Cloth& c) { c.prev_x.pop_back(); }), "prev_x holds 4616 values for 4617 particles");
  EXPECT_EQ(broken(PinMode::top, [](Cloth& c) { c.vertical_alive.pop_back(); }),
            "vertical_alive does not hold columns * (rows - 1) flags");
  EXPECT_EQ(broken(PinMode::top, [](Cloth& c) { c.horizontal_alive.push_back(1.0f); }),
            "horizontal_alive does not hold (columns - 1) * rows flags");
  EXPECT_EQ(broken(PinMode::top, [](Cloth& c) { c.inv_mass[c.slot(10, 3)] = 0.5f; }),
            "particle (10, 3) has an inverse mass neither 0 nor 1");
  EXPECT_EQ(broken(PinMode::top, [](Cloth& c) { c.inv_mass[c.slot(10, 3)] = 0.0f; }),
            "row 10 holds a pinned particle but is marked pinless (relaxation would move it)");
  EXPECT_EQ(broken(PinMode::top, [](Cloth& c) { c.inv_mass[c.slot(0, 4)] = 1.0f; }),
            "pinned_count() differs from the particles of inverse mass 0");
  EXPECT_EQ(broken(PinMode::corners,
                   [](Cloth& c) {
                     c.inv_mass[c.slot(0, 0)] = 1.0f;
                     c.inv_mass[c.slot(0, 80)] = 1.0f;
                   }),
            "row 0 is marked as holding a pin but holds none");
}

// ---- the step -------------------------------------------------------------------------

struct Scene {
  SimDef def = default_scene();
  StepConstants k = StepConstants::from(def);
  Cloth cloth{def.cloth, def.world, k.gravity_h2};
  InlineExecutor one;
  StepContext context(std::span<const PointerSegment> segments = {}) { return StepContext{k, segments, one}; }
};

TEST(StepEntryProblem, NamesWhatTheStagesWouldTripOver) {
  auto entry = [](const std::function<void(Scene&)>& spoil) {
    Scene s;
    spoil(s);
    return step_entry_problem(s.cloth, s.context());
  };
  EXPECT_EQ(entry([](Scene&) {}), "");
  EXPECT_EQ(entry([](Scene& s) { s.cloth.inv_mass.pop_back(); }),
            "x, y, prev_x, prev_y and inv_mass must each hold columns * rows values");
  EXPECT_EQ(entry([](Scene& s) { s.cloth.vertical_alive.clear(); }),
            "the link flags must be (columns - 1) * rows horizontal and columns * (rows - 1) vertical");
  EXPECT_EQ(entry([](Scene& s) { s.k.iterations = 0; }), "K, the relaxation passes, must be at least 1");
  for (const float rest : {0.0f, -5.0f, kNaN, kInf}) {
    EXPECT_EQ(entry([rest](Scene& s) { s.k.rest = rest; }), "the links' rest length must be positive and finite")
        << rest;
  }
  EXPECT_EQ(entry([](Scene& s) { s.k.stiffness = 0.0f; }), "the stiffness must lie in (0, 1]");
  EXPECT_EQ(entry([](Scene& s) { s.k.gravity_h2 = kInf; }), "the gravity gain per substep must be finite");
  EXPECT_EQ(entry([](Scene& s) { s.k.kernels = nullptr; }), "no kernels: StepConstants::from resolves them");
  Scene s;
  const PointerSegment unknown{1, 1, 2, 2, 0, 0, static_cast<PointerAction>(9), 0};
  EXPECT_EQ(step_entry_problem(s.cloth, s.context({&unknown, 1})), "a segment has no known action");
}

// Each constant's range holds exactly at its closed edges and refuses just past them, with
// the sentence that names it.
TEST(StepEntryProblem, EachConstantsRangeHoldsAtItsEdgesAndRefusesJustPast) {
  auto entry = [](const std::function<void(Scene&)>& spoil) {
    Scene s;
    spoil(s);
    return step_entry_problem(s.cloth, s.context());
  };
  const float below0 = -std::numeric_limits<float>::denorm_min();
  const float above1 = std::nextafter(1.0f, 2.0f);
  EXPECT_EQ(entry([](Scene& s) { s.k.iterations = 1; }), "");
  EXPECT_EQ(entry([](Scene& s) { s.k.iterations = -1; }), "K, the relaxation passes, must be at least 1");
  EXPECT_EQ(entry([](Scene& s) { s.k.rest = std::numeric_limits<float>::denorm_min(); }), "");
  EXPECT_EQ(entry([](Scene& s) { s.k.stiffness = 1.0f; }), "");
  EXPECT_EQ(entry([&](Scene& s) { s.k.stiffness = above1; }), "the stiffness must lie in (0, 1]");
  EXPECT_EQ(entry([](Scene& s) { s.k.stiffness = kNaN; }), "the stiffness must lie in (0, 1]");
  const std::string damping = "the velocity kept per substep must lie in [0, 1]";
  EXPECT_EQ(entry([](Scene& s) { s.k.damping_factor = 0.0f; }), "");
  EXPECT_EQ(entry([](Scene& s) { s.k.damping_factor = 1.0f; }), "");
  EXPECT_EQ(entry([&](Scene& s) { s.k.damping_factor = below0; }), damping);
  EXPECT_EQ(entry([&](Scene& s) { s.k.damping_factor = above1; }), damping);
  EXPECT_EQ(entry([](Scene& s) { s.k.damping_factor = kNaN; }), damping);
  EXPECT_EQ(entry([](Scene& s) { s.k.gravity_h2 = -kInf; }), "the gravity gain per substep must be finite");
  EXPECT_EQ(entry([](Scene& s) { s.k.gravity_h2 = kNaN; }), "the gravity gain per substep must be finite");
  const std::string tear = "the tear distance must be positive";
  EXPECT_EQ(entry([](Scene& s) { s.k.tear = true, s.k.tear_distance = 0.0f; }), tear);
  EXPECT_EQ(entry([](Scene& s) { s.k.tear = true, s.k.tear_distance = kNaN; }), tear);
  EXPECT_EQ(entry([](Scene& s) { s.k.tear = false, s.k.tear_distance = 0.0f; }), "") << "no tear test, no distance";
  EXPECT_EQ(entry([](Scene& s) { s.k.tear = true, s.k.tear_distance = kInf; }), "") << "never tears";
  const std::string radii = "the pointer radii must be finite and not negative";
  EXPECT_EQ(entry([](Scene& s) { s.k.influence_radius = 0.0f, s.k.tear_radius = 0.0f; }), "");
  EXPECT_EQ(entry([&](Scene& s) { s.k.influence_radius = below0; }), radii);
  EXPECT_EQ(entry([&](Scene& s) { s.k.tear_radius = below0; }), radii);
  EXPECT_EQ(entry([](Scene& s) { s.k.influence_radius2 = kInf; }), radii);
  EXPECT_EQ(entry([](Scene& s) { s.k.tear_radius2 = kNaN; }), radii);
  const std::string follow = "the smooth profile's fraction must lie in [0, 1]";
  EXPECT_EQ(entry([](Scene& s) { s.k.smooth_follow = 0.0f; }), "");
  EXPECT_EQ(entry([](Scene& s) { s.k.smooth_follow = 1.0f; }), "");
  EXPECT_EQ(entry([&](Scene& s) { s.k.smooth_follow = below0; }), follow);
  EXPECT_EQ(entry([&](Scene& s) { s.k.smooth_follow = above1; }), follow);
  EXPECT_EQ(entry([](Scene& s) { s.k.sleep_motion = 0.0f; }), "");
  EXPECT_EQ(entry([&](Scene& s) { s.k.sleep_motion = below0; }), "the still threshold must not be negative");
  EXPECT_EQ(entry([](Scene& s) { s.k.sleep_motion = kNaN; }), "the still threshold must not be negative");
  const std::string walls = "the walls must be finite";
  EXPECT_EQ(entry([](Scene& s) { s.k.bounds = true, s.k.lo_x = -kInf; }), walls);
  EXPECT_EQ(entry([](Scene& s) { s.k.bounds = true, s.k.hi_x = kInf; }), walls);
  EXPECT_EQ(entry([](Scene& s) { s.k.bounds = true, s.k.lo_y = kNaN; }), walls);
  EXPECT_EQ(entry([](Scene& s) { s.k.bounds = true, s.k.hi_y = kInf; }), walls);
  EXPECT_EQ(entry([](Scene& s) { s.k.bounds = false, s.k.hi_y = kInf; }), "") << "no walls, no wall positions";
  EXPECT_EQ(entry([](Scene& s) { s.k.simd = SimdTarget::automatic; }), "no kernels: StepConstants::from resolves them");
}

TEST(SubstepProblem, NamesAMovedPinAStateThatTurnedNonFiniteAndAFreeParticleOutside) {
  Scene s;
  const std::size_t pinned = s.cloth.slot(0, 40), free = s.cloth.slot(20, 21);
  ASSERT_EQ(s.cloth.inv_mass[pinned], 0.0f);
  auto after = [&](const std::function<void(Cloth&)>& change, std::span<const PointerSegment> segments = {}) {
    Cloth c = s.cloth;
    const SubstepBefore before = SubstepBefore::of(c, segments);
    change(c);
    return substep_problem(before, c, s.k);
  };
  EXPECT_EQ(after([](Cloth&) {}), "");
  EXPECT_EQ(after([&](Cloth& c) { c.x[free] += 1.0f; }), "") << "free particles move";
  EXPECT_EQ(after([&](Cloth& c) { c.x[pinned] += 1e-3f; }), "a pinned particle moved in the substep");
  EXPECT_EQ(after([&](Cloth& c) { c.prev_y[pinned] = std::nextafter(c.prev_y[pinned], 0.0f); }),
            "a pinned particle moved in the substep");
  EXPECT_EQ(after([&](Cloth& c) { c.prev_x[free] = kNaN; }),
            "particle (20, 21) is not finite after a substep from a finite state");
  EXPECT_EQ(after([&](Cloth& c) { c.x[free] = -50.0f; }),
            "particle (20, 21) is free and outside the walls after the bounds stage");
  // From a state or segments that were not finite, nothing is promised but the pins.
  Cloth poisoned = s.cloth;
  poisoned.y[free] = kNaN;
  const SubstepBefore before = SubstepBefore::of(poisoned, {});
  EXPECT_FALSE(before.finite);
  poisoned.x[free] = kInf;
  EXPECT_EQ(substep_problem(before, poisoned, s.k), "");
  const PointerSegment nan_segment{kNaN, 1, 2, 2, 0, 0, PointerAction::influence, 0};
  EXPECT_EQ(after([&](Cloth& c) { c.x[free] = kNaN; }, {&nan_segment, 1}), "");
  // With bounds off there are no walls to be outside of.
  s.k.bounds = false;
  EXPECT_EQ(after([&](Cloth& c) { c.x[free] = -50.0f; }), "");
}

// Each of the four walls is checked, on it is inside, an axis whose walls cross has no
// inside to leave, infinity is not finite, and the particle is named by its logical
// column whether it is stored with the even or the odd ones.
TEST(SubstepProblem, EachWallIsCheckedAndTheParticleIsNamedByItsColumn) {
  Scene s;
  const std::size_t even = s.cloth.slot(20, 20), odd = s.cloth.slot(20, 21);
  auto after = [&](const std::function<void(Cloth&)>& change) {
    Cloth c = s.cloth;
    const SubstepBefore before = SubstepBefore::of(c, {});
    change(c);
    return substep_problem(before, c, s.k);
  };
  const std::string outside = " is free and outside the walls after the bounds stage";
  EXPECT_EQ(after([&](Cloth& c) { c.x[even] = s.k.hi_x + 1.0f; }), "particle (20, 20)" + outside);
  EXPECT_EQ(after([&](Cloth& c) { c.y[odd] = s.k.hi_y + 1.0f; }), "particle (20, 21)" + outside);
  EXPECT_EQ(after([&](Cloth& c) { c.y[even] = s.k.lo_y - 1.0f; }), "particle (20, 20)" + outside);
  EXPECT_EQ(after([&](Cloth& c) { c.x[odd] = s.k.lo_x - 1.0f; }), "particle (20, 21)" + outside);
  EXPECT_EQ(after([&](Cloth& c) { c.x[even] = s.k.hi_x, c.y[even] = s.k.hi_y; }), "") << "on the wall is inside";
  EXPECT_EQ(after([&](Cloth& c) { c.x[odd] = s.k.lo_x, c.y[odd] = s.k.lo_y; }), "") << "on the wall is inside";
  EXPECT_EQ(after([&](Cloth& c) { c.y[even] = kInf; }),
            "particle (20, 20) is not finite after a substep from a finite state");
  EXPECT_EQ(after([&](Cloth& c) { c.prev_x[odd] = -kInf; }),
            "particle (20, 21) is not finite after a substep from a finite state");
  Scene crossed;
  std::swap(crossed.k.lo_x, crossed.k.hi_x);
  Cloth c = crossed.cloth;
  const SubstepBefore before = SubstepBefore::of(c, {});
  c.x[even] = crossed.k.lo_x + 50.0f;
  EXPECT_EQ(substep_problem(before, c, crossed.k), "") << "crossed walls: that axis has no inside";
  c.y[even] = crossed.k.hi_y + 1.0f;
  EXPECT_EQ(substep_problem(before, c, crossed.k), "particle (20, 20)" + outside) << "the other axis still has one";
}

// Every coordinate of a segment counts: one that is not finite leaves nothing promised.
TEST(SubstepBefore, IsNotFiniteForAnyCoordinateOfAnySegmentOrOfTheState) {
  Scene s;
  const PointerSegment fine{1, 2, 3, 4, 0.5f, 0.25f, PointerAction::influence, 0};
  EXPECT_TRUE(SubstepBefore::of(s.cloth, {&fine, 1}).finite);
  for (int field = 0; field < 6; ++field) {
    PointerSegment bad = fine;
    float* coordinates[] = {&bad.from_x, &bad.from_y, &bad.to_x, &bad.to_y, &bad.disp_x, &bad.disp_y};
    *coordinates[field] = field % 2 == 0 ? kNaN : kInf;
    const PointerSegment both[] = {fine, bad};
    EXPECT_FALSE(SubstepBefore::of(s.cloth, both).finite) << "field " << field;
  }
  for (int array = 0; array < 4; ++array) {
    Cloth c = s.cloth;
    std::vector<float>* arrays[] = {&c.x, &c.y, &c.prev_x, &c.prev_y};
    arrays[array]->back() = -kInf;
    EXPECT_FALSE(SubstepBefore::of(c, {}).finite) << "array " << array;
  }
}

// The runs relax_set_rows hands the kernels, as cloth.hpp lays them out.
struct LinkRunSlots {
  std::size_t a0, b0;
  const LinkFlag* alive;
  int n;
};
LinkRunSlots run_of(const Cloth& c, LinkSet set, int r) {
  const std::size_t C = static_cast<std::size_t>(c.columns()), E = static_cast<std::size_t>(c.even_count());
  const std::size_t row = static_cast<std::size_t>(r);
  switch (set) {
    case LinkSet::horizontal_even:
      return {row * C, row * C + E, c.horizontal_alive.data() + row * (C - 1), c.columns() / 2};
    case LinkSet::horizontal_odd:
      return {row * C + E, row * C + 1, c.horizontal_alive.data() + row * (C - 1) + C / 2, (c.columns() - 1) / 2};
    case LinkSet::vertical_even:
    case LinkSet::vertical_odd: {
      const std::size_t q = 2 * row + (set == LinkSet::vertical_odd ? 1 : 0);
      return {q * C, (q + 1) * C, c.vertical_alive.data() + q * C, c.columns()};
    }
  }
  return {};
}

TEST(RunProblem, NoneForTheLayoutsRunsAndOneForEachWayARunCanBeWrong) {
  for (const auto& [columns, rows] : {std::pair{2, 2}, std::pair{3, 5}, std::pair{81, 57}, std::pair{6, 7}}) {
    ClothDef def;
    def.columns = columns;
    def.rows = rows;
    const Cloth c(def, WorldDef{}, 0.0f);
    for (const auto& [set, count] :
         {std::pair{LinkSet::horizontal_even, rows}, std::pair{LinkSet::horizontal_odd, rows},
          std::pair{LinkSet::vertical_even, rows / 2}, std::pair{LinkSet::vertical_odd, (rows - 1) / 2}}) {
      for (int r = 0; r < count; ++r) {
        const LinkRunSlots run = run_of(c, set, r);
        EXPECT_EQ(run_problem(c, set, r, run.a0, run.b0, run.alive, run.n), "")
            << columns << "x" << rows << " set " << static_cast<int>(set) << " row " << r;
      }
    }
  }
  const Cloth c = default_cloth();
  const LinkRunSlots even = run_of(c, LinkSet::horizontal_even, 3);
  auto problem = [&](std::size_t a0, std::size_t b0, const LinkFlag* alive, int n,
                     LinkSet set = LinkSet::horizontal_even,
                     int r = 3) { return run_problem(c, set, r, a0, b0, alive, n); };
  EXPECT_EQ(problem(even.a0 + 1, even.b0 + 1, even.alive + 1, even.n),
            "a run does not start at its set's first link in its row");
  EXPECT_EQ(problem(even.a0, even.b0, even.alive, even.n - 1), "a run does not hold every link of its set in its row");
  EXPECT_EQ(problem(even.a0, even.a0 + 2, even.alive, even.n),
            "a run's two ends overlap: a particle in two of its links");
  EXPECT_EQ(problem(c.particle_count() - 2, even.b0, even.alive, even.n),
            "a link's end lies outside the particle arrays");
  EXPECT_EQ(problem(even.a0, even.b0, c.horizontal_alive.data() + c.horizontal_alive.size() - 2, even.n),
            "a run's flags lie outside its flag array");
  const LinkRunSlots vertical = run_of(c, LinkSet::vertical_odd, 27);  // rows 55 and 56, the last pair
  EXPECT_EQ(problem(vertical.a0, vertical.b0, vertical.alive, vertical.n, LinkSet::vertical_odd, 27), "");
  EXPECT_EQ(problem(vertical.a0, vertical.b0, vertical.alive, vertical.n, LinkSet::vertical_odd, 28),
            "a vertical run joins rows outside the cloth");
}

// Every check of run_problem on its own: each of a run's three starts moved by one link
// (away from the other end, so nothing overlaps) is refused as a wrong start, as is a run
// handed in for another row or set; rows just outside the cloth are refused for every set.
TEST(RunProblem, EachStartAndEachRowEdgeIsCheckedOnItsOwn) {
  const Cloth c = default_cloth();  // 81 x 57: 40 links in each horizontal set
  constexpr const char* kWrongStart = "a run does not start at its set's first link in its row";
  for (const auto& [each_set, each_row] :
       {std::pair{LinkSet::horizontal_even, 3}, std::pair{LinkSet::horizontal_odd, 3},
        std::pair{LinkSet::vertical_even, 10}, std::pair{LinkSet::vertical_odd, 10}}) {
    const LinkSet set = each_set;  // (clang 14 cannot capture a structured binding)
    const int r = each_row;
    const LinkRunSlots run = run_of(c, set, r);
    const std::size_t a_away = run.a0 < run.b0 ? run.a0 - 1 : run.a0 + 1;
    const std::size_t b_away = run.b0 < run.a0 ? run.b0 - 1 : run.b0 + 1;
    const auto problem = [&](std::size_t a0, std::size_t b0, const LinkFlag* alive, int row) {
      return run_problem(c, set, row, a0, b0, alive, run.n);
    };
    EXPECT_EQ(problem(run.a0, run.b0, run.alive, r), "") << static_cast<int>(set);
    EXPECT_EQ(problem(a_away, run.b0, run.alive, r), kWrongStart) << static_cast<int>(set);
    EXPECT_EQ(problem(run.a0, b_away, run.alive, r), kWrongStart) << static_cast<int>(set);
    EXPECT_EQ(problem(run.a0, run.b0, run.alive + 1, r), kWrongStart) << static_cast<int>(set);
    EXPECT_EQ(problem(run.a0, run.b0, run.alive - 1, r), kWrongStart) << static_cast<int>(set);
    const LinkRunSlots next = run_of(c, set, r + 1);
    EXPECT_EQ(problem(next.a0, next.b0, next.alive, r), kWrongStart) << static_cast<int>(set);
  }
  const LinkRunSlots odd = run_of(c, LinkSet::horizontal_odd, 3);
  EXPECT_EQ(run_problem(c, LinkSet::horizontal_even, 3, odd.a0, odd.b0, odd.alive, odd.n), kWrongStart);
  // The narrowest cloths: a horizontal set of one link a row (2 or 3 columns) is still
  // checked for its start; the 2-column odd set has none, so its empty run has no start.
  for (const auto& [columns, set] : {std::pair{3, LinkSet::horizontal_even}, std::pair{3, LinkSet::horizontal_odd},
                                     std::pair{2, LinkSet::horizontal_even}, std::pair{3, LinkSet::vertical_even},
                                     std::pair{3, LinkSet::vertical_odd}}) {
    ClothDef def;
    def.columns = columns;
    def.rows = 5;
    const Cloth narrow(def, WorldDef{}, 0.0f);
    const LinkRunSlots next = run_of(narrow, set, 1);
    EXPECT_EQ(run_problem(narrow, set, 0, next.a0, next.b0, next.alive, next.n), kWrongStart) << columns;
  }
  ClothDef two_columns;
  two_columns.columns = 2;
  two_columns.rows = 5;
  const Cloth two(two_columns, WorldDef{}, 0.0f);
  EXPECT_EQ(run_problem(two, LinkSet::horizontal_odd, 0, 0, 0, two.horizontal_alive.data(), 0), "");
  EXPECT_EQ(run_problem(two, LinkSet::horizontal_even, 0, 0, 0, two.horizontal_alive.data(), 1),
            "a run's two ends overlap: a particle in two of its links");

  const int rows = c.rows();
  const LinkRunSlots first = run_of(c, LinkSet::horizontal_even, 0);
  const LinkRunSlots last = run_of(c, LinkSet::horizontal_even, rows - 1);
  for (const LinkSet set : {LinkSet::horizontal_even, LinkSet::horizontal_odd}) {
    const LinkRunSlots top = run_of(c, set, 0), bottom = run_of(c, set, rows - 1);
    EXPECT_EQ(run_problem(c, set, -1, top.a0, top.b0, top.alive, top.n),
              "a horizontal run lies in a row outside the cloth");
    EXPECT_EQ(run_problem(c, set, rows, bottom.a0, bottom.b0, bottom.alive, bottom.n),
              "a horizontal run lies in a row outside the cloth");
  }
  const LinkRunSlots even_top = run_of(c, LinkSet::vertical_even, 0);
  const LinkRunSlots even_last = run_of(c, LinkSet::vertical_even, rows / 2 - 1);
  constexpr const char* kRowsOutside = "a vertical run joins rows outside the cloth";
  EXPECT_EQ(
      run_problem(c, LinkSet::vertical_even, rows / 2 - 1, even_last.a0, even_last.b0, even_last.alive, even_last.n),
      "");
  EXPECT_EQ(run_problem(c, LinkSet::vertical_even, rows / 2, even_last.a0, even_last.b0, even_last.alive, even_last.n),
            kRowsOutside);
  EXPECT_EQ(run_problem(c, LinkSet::vertical_even, -1, even_top.a0, even_top.b0, even_top.alive, even_top.n),
            kRowsOutside);
  EXPECT_EQ(run_problem(c, LinkSet::vertical_odd, -1, even_top.a0, even_top.b0, even_top.alive, even_top.n),
            kRowsOutside);

  constexpr const char* kEndsOutside = "a link's end lies outside the particle arrays";
  // Row 3, not row 0: there a0 + (size_t)-1 wraps below the particle count, so only the
  // n < 0 test refuses it.
  const LinkRunSlots middle = run_of(c, LinkSet::horizontal_even, 3);
  EXPECT_EQ(run_problem(c, LinkSet::horizontal_even, 3, middle.a0, middle.b0, middle.alive, -1), kEndsOutside);
  EXPECT_EQ(run_problem(c, LinkSet::horizontal_even, rows - 1, last.a0, c.particle_count() - 2, last.alive, last.n),
            kEndsOutside);
  const auto* misaligned = reinterpret_cast<const LinkFlag*>(reinterpret_cast<std::uintptr_t>(first.alive) + 1);
  EXPECT_EQ(run_problem(c, LinkSet::horizontal_even, 0, first.a0, first.b0, misaligned, first.n),
            "a run's flags lie outside its flag array");
  EXPECT_EQ(run_problem(c, LinkSet::horizontal_even, 0, first.a0, first.b0, c.vertical_alive.data(), first.n),
            "a run's flags lie outside its flag array");
}

TEST(SplitProblem, SplitRangeCoversEveryItemOnceForEveryCount) {
  for (int items = 0; items <= 300; ++items) {
    for (int tasks = 1; tasks <= 64; ++tasks) ASSERT_EQ(split_problem(items, tasks), "") << items << " / " << tasks;
  }
  EXPECT_EQ(split_problem(1 << 24, 7), "");
  EXPECT_EQ(split_problem(-1, 2), "a split needs items >= 0 and at least one task");
  EXPECT_EQ(split_problem(10, 0), "a split needs items >= 0 and at least one task");
}

TEST(SegmentsProblem, NamesTheSourceOfABadSegment) {
  const PointerSegment fine{1, 2, 3, 4, 0.5f, 0, PointerAction::tear, 1};
  EXPECT_EQ(segments_problem({&fine, 1}, 2), "");
  PointerSegment s = fine;
  s.disp_y = kInf;
  EXPECT_EQ(segments_problem({&s, 1}, 2), "the segment of source 1 is not finite");
  s = fine;
  s.source = 2;
  EXPECT_EQ(segments_problem({&s, 1}, 2), "the segment of source 2 names no slot");
  s = fine;
  s.action = PointerAction::none;
  EXPECT_EQ(segments_problem({&s, 1}, 2), "the segment of source 1 does not act");
}

// ---- the checks compiled in, or out ----------------------------------------------------

TEST(Invariants, TheLibraryWasBuiltWithTheChecksTheTestsSee) { EXPECT_EQ(asserts_compiled_in(), kAssertsEnabled); }

TEST(Invariants, CompiledOutChecksEvaluateNothing) {
  if (kAssertsEnabled) GTEST_SKIP() << "the sim's checks are compiled into this build";
  int evaluated = 0;
  CURTAIN_ASSERT(++evaluated > 100, "never evaluated");
  CURTAIN_VALIDATE(std::to_string(++evaluated));
  EXPECT_EQ(evaluated, 0);
  // A bad def goes through unchecked (the config would have refused it).
  SimDef def = default_scene();
  def.step.max_substeps = 0;
  Simulation sim(def, 2);
  EXPECT_EQ(sim.def().step.max_substeps, 0);
}

TEST(InvariantsDeathTest, AFailedCheckPrintsWhereWhatAndWhyAndAborts) {
  EXPECT_DEATH(detail::invariant_failed("server/sim/src/x.cpp", 12, "n > 0", "n counts links"),
               "server/sim/src/x\\.cpp:12: sim invariant failed: n > 0: n counts links\n");
}

// ---- each kind of check, firing ---------------------------------------------------------

class InvariantsFire : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!kAssertsEnabled) GTEST_SKIP() << "the sim's checks are compiled out of this build (CURTAIN_SIM_ASSERTS=OFF)";
  }
};
using InvariantsFireDeathTest = InvariantsFire;

TEST_F(InvariantsFireDeathTest, ABadDefStopsTheSimulationTheClothAndTheConstants) {
  SimDef def = default_scene();
  def.cloth.spacing = 0.0f;
  EXPECT_DEATH(Simulation(def, 2),
               "sim invariant failed: def.problem\\(\\): cloth.spacing = 0 is outside \\(0, 1000\\]");
  Simulation sim(default_scene(), 2);
  SimDef no_passes = default_scene();
  no_passes.step.iterations = 0;
  EXPECT_DEATH(sim.set_def(no_passes), "step.iterations = 0 is outside \\[1, 1000\\]");
  ClothDef one_column;
  one_column.columns = 1;
  EXPECT_DEATH(Cloth(one_column, WorldDef{}, 0.0f), "columns = 1 is outside \\[2, 4096\\]");
  SimDef no_time = default_scene();
  no_time.step.timestep_ns = 0;
  EXPECT_DEATH(StepConstants::from(no_time), "step.timestep_ns = 0 is outside");
}

TEST_F(InvariantsFireDeathTest, TheStepRefusesArraysOfDifferentLengthsKBelowOneAndABadRestLength) {
  Scene short_prev;
  short_prev.cloth.prev_y.pop_back();
  EXPECT_DEATH(step(short_prev.cloth, short_prev.context()), "x, y, prev_x, prev_y and inv_mass must each hold");
  Scene no_passes;
  no_passes.k.iterations = 0;
  EXPECT_DEATH(step(no_passes.cloth, no_passes.context()), "K, the relaxation passes, must be at least 1");
  Scene no_rest;
  no_rest.k.rest = 0.0f;
  EXPECT_DEATH(step(no_rest.cloth, no_rest.context()), "rest length must be positive and finite");
}

// A stage with a bug, for the substep's checks to catch: the scalar kernels with one of
// them replaced.
std::uint32_t integrate_moving_everything(const ParticleArrays& p, int begin, int end, const IntegrateConstants&) {
  for (int i = begin; i < end; ++i) p.x[i] += 1.0f;
  return 0;
}
std::uint32_t integrate_to_nan(const ParticleArrays& p, int begin, int end, const IntegrateConstants&) {
  for (int i = begin; i < end; ++i) p.y[i] = p.inv_mass[i] > 0.0f ? kNaN : p.y[i];
  return 0;
}
void bounds_doing_nothing(const ParticleArrays&, int, int, const Walls&) {}

TEST_F(InvariantsFireDeathTest, ASubstepThatMovesAPinMakesANaNOrLeavesTheBoxStops) {
  Scene s;
  const StepOutput fine = step(s.cloth, s.context());  // the real kernels pass
  EXPECT_EQ(fine.links_torn, 0u);
  Kernels kernels = scalar_kernels();
  s.k.kernels = &kernels;
  kernels.integrate = integrate_moving_everything;
  EXPECT_DEATH(step(s.cloth, s.context()), "a pinned particle moved in the substep");
  kernels.integrate = integrate_to_nan;
  EXPECT_DEATH(step(s.cloth, s.context()), "is not finite after a substep from a finite state");
  kernels = scalar_kernels();
  kernels.bounds = bounds_doing_nothing;
  const std::size_t free = s.cloth.slot(30, 30);
  s.cloth.x[free] = s.cloth.prev_x[free] = -40.0f;
  EXPECT_DEATH(step(s.cloth, s.context()), "particle \\(30, 30\\) is free and outside the walls");
}

// Executors that break their contract (executor.hpp): every task, exactly once.
class SkippingExecutor final : public Executor {
 public:
  int concurrency() const override { return 2; }
  void run(int, TaskRef task) override { task(0); }
};
class RepeatingExecutor final : public Executor {
 public:
  int concurrency() const override { return 2; }
  void run(int count, TaskRef task) override {
    for (int i = 0; i < count; ++i) task(i);
    task(0);
  }
};

TEST_F(InvariantsFireDeathTest, AnExecutorThatSkipsOrRepeatsATaskStops) {
  Scene s;
  SkippingExecutor skipping;
  EXPECT_DEATH(step(s.cloth, StepContext{s.k, {}, skipping}), "the executor must run every task exactly once");
  RepeatingExecutor repeating;
  EXPECT_DEATH(step(s.cloth, StepContext{s.k, {}, repeating}), "the executor must run every task exactly once");
  EXPECT_DEATH(split_range(10, 0, 0), "split_range: part index out of range");
  EXPECT_DEATH(split_range(10, 4, 4), "split_range: part index out of range");
}

TEST_F(InvariantsFireDeathTest, AKernelGivenABackwardRangeStops) {
  Scene s;
  const Kernels& kernels = scalar_kernels();
  const ParticleArrays p{s.cloth.x.data(), s.cloth.y.data(), s.cloth.prev_x.data(), s.cloth.prev_y.data(),
                         s.cloth.inv_mass.data()};
  EXPECT_DEATH(kernels.integrate(p, 5, 3, IntegrateConstants{1, 0, 0}), "a kernel's range must be \\[begin, end\\)");
  EXPECT_DEATH(kernels.bounds(p, -1, 3, Walls{0, 1, 0, 1}), "a kernel's range must be \\[begin, end\\)");
}

// Samples the sim takes (finite) but so far apart that their motion is not a float: the
// input never sends them (it drops a sample a world size outside the box), and a debug
// build stops on the segment instead of letting it make the cloth infinite.
TEST_F(InvariantsFireDeathTest, ASegmentThatIsNotFiniteStopsTheSimulation) {
  auto run = [] {
    Simulation sim(default_scene(), 2);
    InlineExecutor one;
    PointerSample far;
    far.x = 3e38f;
    far.y = 100.0f;
    sim.push(far);
    far.time_ns = 33 * kMs;
    far.x = -3e38f;
    sim.push(far);
    for (int i = 0; i < 5; ++i) sim.substep(one);
  };
  EXPECT_DEATH(run(), "the segment of source 0 is not finite");
}

TEST_F(InvariantsFireDeathTest, TheFixedStepClockRefusesNoTimestepNoSubstepsAndABadRedeal) {
  EXPECT_DEATH(FixedStepClock(0, 5), "h, the substep, must be positive");
  EXPECT_DEATH(FixedStepClock(15 * kMs, 0), "at least one substep per frame");
  FixedStepClock clock(15 * kMs, 5);
  EXPECT_DEATH(clock.set_timestep(-1), "h, the substep, must be positive");
  EXPECT_DEATH(clock.set_max_substeps(0), "at least one substep per frame");
  EXPECT_DEATH(clock.redeal(15 * kMs, -1, 0), "redeal: the old h positive");
  EXPECT_DEATH(clock.redeal(15 * kMs, 0, 2), "redeal: the old h positive");
  EXPECT_DEATH(clock.redeal(15 * kMs, 0, -1), "redeal: the old h positive");
  EXPECT_EQ(clock.advance(100 * kMs), 5) << "a clock used as it should be passes its checks";
}

}  // namespace
}  // namespace curtain::sim::testing
