#include "curtain/sim/simulation.hpp"

#include <algorithm>
#include <bit>
#include <cmath>

#include "curtain/sim/assert.hpp"
#include "curtain/sim/time_ordered.hpp"
#include "step_checks.hpp"

namespace curtain::sim {

namespace {

float gravity_h2(const SimDef& def) { return StepConstants::from(def).gravity_h2; }

// A def built by hand (a test, a tool) is checked before anything is sized from it; the
// config has refused a bad value long before.
const SimDef& checked(const SimDef& def) {
  CURTAIN_VALIDATE(def.problem());
  return def;
}

}  // namespace

bool rebuilds_cloth(const SimDef& from, const SimDef& to) {
  return from.cloth.columns != to.cloth.columns || from.cloth.rows != to.cloth.rows ||
         from.cloth.spacing != to.cloth.spacing || from.cloth.pin != to.cloth.pin ||
         from.cloth.pin_every != to.cloth.pin_every || from.cloth.top != to.cloth.top ||
         from.world.width != to.world.width ||
         // The floor pin modes lay the rows out down to the floor line.
         (pins_on_floor(to.cloth.pin) && floor_line(from.world) != floor_line(to.world));
}

Simulation::Simulation(const SimDef& def, std::size_t pointer_capacity)
    : def_(checked(def)),
      constants_(StepConstants::from(def)),
      cloth_(def.cloth, def.world, gravity_h2(def)),
      pointers_(pointer_capacity, def.step.timestep_ns, def.pointer.timeout_ns) {
  pointers_.set_profile(def.pointer.profile);
  scratch_.fit(cloth_);
}

bool Simulation::set_def(const SimDef& def) {
  CURTAIN_VALIDATE(def.problem());
  const bool rebuild = rebuilds_cloth(def_, def);
  def_ = def;
  constants_ = StepConstants::from(def_);
  pointers_.set_timing(def_.step.timestep_ns, def_.pointer.timeout_ns);
  pointers_.set_profile(def_.pointer.profile);
  if (rebuild) {
    cloth_ = Cloth(def_.cloth, def_.world, constants_.gravity_h2);
    scratch_.fit(cloth_);
    links_torn_ = 0;
  }
  wake();
  return rebuild;
}

void Simulation::set_pointer_capacity(std::size_t capacity) {
  if (capacity == pointers_.capacity()) return;
  pointers_.set_capacity(capacity);
  wake();
}

void Simulation::restart() {
  cloth_ = Cloth(def_.cloth, def_.world, constants_.gravity_h2);
  scratch_.fit(cloth_);
  links_torn_ = 0;
  ++counters_.restarts;
  wake();
}

bool Simulation::load_cloth_state(const Cloth& state, std::uint64_t state_links_torn, std::int64_t state_timestep_ns) {
  if (state.particle_count() != cloth_.particle_count() || state.link_count() != cloth_.link_count() ||
      state.columns() != cloth_.columns()) {
    return false;
  }
  // Exactly 1 at the same h, so a run restarted from its own state is unchanged bit for bit.
  const double scale = static_cast<double>(def_.step.timestep_ns) / static_cast<double>(state_timestep_ns);
  for (std::size_t i = 0; i < state.particle_count(); ++i) {
    cloth_.x[i] = state.x[i];
    cloth_.y[i] = state.y[i];
    cloth_.prev_x[i] =
        scale == 1.0 ? state.prev_x[i]
                     : static_cast<float>(state.x[i] - (static_cast<double>(state.x[i]) - state.prev_x[i]) * scale);
    cloth_.prev_y[i] =
        scale == 1.0 ? state.prev_y[i]
                     : static_cast<float>(state.y[i] - (static_cast<double>(state.y[i]) - state.prev_y[i]) * scale);
  }
  cloth_.horizontal_alive = state.horizontal_alive;
  cloth_.vertical_alive = state.vertical_alive;
  links_torn_ = state_links_torn;
  scratch_.invalidate();
  wake();
  return true;
}

void Simulation::set_gravity_enabled(bool on) {
  def_.step.gravity_enabled = on;
  constants_ = StepConstants::from(def_);
  wake();
}

void Simulation::wake() {
  asleep_ = false;
  quiet_ns_ = 0;
}

void Simulation::push(const PointerSample& sample) {
  if (!std::isfinite(sample.x) || !std::isfinite(sample.y) || !std::isfinite(sample.strength)) {
    ++counters_.samples_rejected;
    return;
  }
  insert_by_time(pending_, sample);
}

void Simulation::apply_due_samples() {
  while (!pending_.empty() && pending_.front().time_ns <= time_ns_) {
    if (pointers_.apply(pending_.front())) {
      ++counters_.samples_applied;
    } else {
      ++counters_.samples_rejected;
    }
    pending_.pop_front();
  }
}

TearTally Simulation::take_tears() {
  TearTally t = tears_;
  tears_ = TearTally{};
  return t;
}

void Simulation::substep(Executor& executor) {
  apply_due_samples();
  pointers_.advance(time_ns_, segments_);
  CURTAIN_VALIDATE(segments_problem(segments_, pointers_.capacity()));
  if (!segments_.empty()) wake();

  if (asleep_) {
    ++counters_.sleeping_substeps;
  } else {
    const StepOutput out = step(cloth_, StepContext{constants_, segments_, executor, abandon_, &scratch_, observer_});
    if (out.abandoned) ++counters_.abandoned_substeps;
    counters_.tears_total += out.links_torn;
    links_torn_ += out.links_torn;
    tears_.add(out);
    if (def_.step.sleep) {
      const bool quiet = segments_.empty() && out.links_torn == 0 && out.moving_particles == 0;
      quiet_ns_ = quiet ? quiet_ns_ + def_.step.timestep_ns : 0;
      asleep_ = quiet && quiet_ns_ >= def_.step.sleep_delay_ns;
    }
  }
  ++counters_.substeps;
  time_ns_ += def_.step.timestep_ns;
}

}  // namespace curtain::sim
