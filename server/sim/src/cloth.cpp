#include "curtain/sim/cloth.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "curtain/sim/assert.hpp"

namespace curtain::sim {

bool edge_column_pinned(int c, int columns, int pin_every) { return c % pin_every == 0 || c == columns - 1; }

namespace {

bool is_pinned(const ClothDef& def, int rows, int r, int c) {
  const bool top_edge = r == 0;
  const bool bottom_edge = r == rows - 1;
  switch (def.pin) {
    case PinMode::top:
      return top_edge && edge_column_pinned(c, def.columns, def.pin_every);
    case PinMode::bottom:
      return bottom_edge && edge_column_pinned(c, def.columns, def.pin_every);
    case PinMode::top_bottom:
      return (top_edge || bottom_edge) && edge_column_pinned(c, def.columns, def.pin_every);
    case PinMode::corners:
      return (top_edge || bottom_edge) && (c == 0 || c == def.columns - 1);
    case PinMode::none:
      return false;
    case PinMode::floor:
      return bottom_edge && edge_column_pinned(c, def.columns, def.pin_every);
    case PinMode::top_floor:
      return (top_edge || bottom_edge) && edge_column_pinned(c, def.columns, def.pin_every);
  }
  return false;
}

}  // namespace

double floor_mode_rows(const ClothDef& cloth, const WorldDef& world) {
  const double height = static_cast<double>(floor_line(world)) - static_cast<double>(cloth.top);
  return std::floor(height / static_cast<double>(cloth.spacing)) + 1.0;
}

int auto_threads(const SimDef& def, int hardware) {
  if (def.step.threads != StepDef::kAutoThreads) return def.step.threads;
  const long long particles = static_cast<long long>(def.cloth.columns) * cloth_rows(def.cloth, def.world);
  if (particles <= kAutoThreadsParticles) return 1;
  return std::clamp(hardware, 1, static_cast<int>(StepDef::threads_range.max));
}

int cloth_rows(const ClothDef& cloth, const WorldDef& world) {
  if (!pins_on_floor(cloth.pin)) return cloth.rows;
  const double rows = floor_mode_rows(cloth, world);
  const double lo = ClothDef::rows_range.min, hi = ClothDef::rows_range.max;
  return static_cast<int>(std::isnan(rows) ? lo : std::clamp(rows, lo, hi));
}

namespace {

// The defs a cloth is built from, checked before any array is sized from them.
const ClothDef& checked(const ClothDef& def, const WorldDef& world) {
  CURTAIN_VALIDATE(def.problem());
  CURTAIN_VALIDATE(world.problem());
  return def;
}

}  // namespace

Cloth::Cloth(const ClothDef& def, const WorldDef& world, float gravity_h2)
    : columns_(checked(def, world).columns),
      rows_(cloth_rows(def, world)),
      even_count_((def.columns + 1) / 2),
      spacing_(def.spacing),
      row_has_pin_(static_cast<std::size_t>(rows_), 0) {
  const std::size_t n = static_cast<std::size_t>(columns_) * rows_;
  x.resize(n);
  y.resize(n);
  prev_x.resize(n);
  prev_y.resize(n);
  inv_mass.resize(n);
  rest_x.resize(n);
  rest_y.resize(n);
  horizontal_alive.assign(static_cast<std::size_t>(columns_ - 1) * rows_, 1.0f);
  vertical_alive.assign(static_cast<std::size_t>(columns_) * (rows_ - 1), 1.0f);

  const float left = world.width / 2.0f - static_cast<float>(columns_ - 1) * spacing_ / 2.0f;
  // Rest y of row r. The floor modes spread the rows evenly from cloth.top down to the
  // floor line and put the bottom row on it exactly (the same float the bottom wall
  // uses); every other mode keeps the original's top + r·spacing, bit for bit.
  const bool on_floor = pins_on_floor(def.pin);
  const float floor_y = floor_line(world);
  auto row_y = [&](int r) {
    if (!on_floor) return def.top + static_cast<float>(r) * spacing_;
    if (r == rows_ - 1) return floor_y;
    const double height = static_cast<double>(floor_y) - static_cast<double>(def.top);
    return static_cast<float>(static_cast<double>(def.top) + height * r / (rows_ - 1));
  };
  for (int r = 0; r < rows_; ++r) {
    const float y_at_rest = row_y(r);
    for (int c = 0; c < columns_; ++c) {
      const std::size_t i = slot(r, c);
      rest_x[i] = left + static_cast<float>(c) * spacing_;
      rest_y[i] = y_at_rest;
      const bool pinned = is_pinned(def, rows_, r, c);
      inv_mass[i] = pinned ? 0.0f : 1.0f;
      x[i] = rest_x[i];
      y[i] = rest_y[i];
      prev_x[i] = rest_x[i];
      // Zero velocity at t = 0 exactly: position Verlet then follows y0 + g·t²/2 for a
      // free particle (x_{-1} = x_0 + g·h²/2 from the Taylor expansion).
      prev_y[i] = pinned ? rest_y[i] : rest_y[i] + 0.5f * gravity_h2;
      if (pinned) {
        ++pinned_count_;
        row_has_pin_[static_cast<std::size_t>(r)] = 1;
      }
    }
  }
  CURTAIN_ASSERT(std::isfinite(gravity_h2), "the gravity gain per substep must be finite");
  CURTAIN_VALIDATE(problem());
}

namespace {

std::string particle(int r, int c) { return "particle (" + std::to_string(r) + ", " + std::to_string(c) + ")"; }

std::string sizes_problem(const Cloth& c) {
  if (c.columns() < 2 || c.rows() < 2) return "a grid of fewer than 2 columns or rows";
  if (c.even_count() != (c.columns() + 1) / 2) return "even_count() is not ceil(columns / 2)";
  const std::size_t n = static_cast<std::size_t>(c.columns()) * c.rows();
  const std::pair<const char*, const std::vector<float>*> arrays[] = {{"x", &c.x},
                                                                      {"y", &c.y},
                                                                      {"prev_x", &c.prev_x},
                                                                      {"prev_y", &c.prev_y},
                                                                      {"inv_mass", &c.inv_mass},
                                                                      {"rest_x", &c.rest_x},
                                                                      {"rest_y", &c.rest_y}};
  for (const auto& [name, array] : arrays) {
    if (array->size() != n) {
      return std::string(name) + " holds " + std::to_string(array->size()) + " values for " + std::to_string(n) +
             " particles";
    }
  }
  if (c.horizontal_alive.size() != static_cast<std::size_t>(c.columns() - 1) * c.rows()) {
    return "horizontal_alive does not hold (columns - 1) * rows flags";
  }
  if (c.vertical_alive.size() != static_cast<std::size_t>(c.columns()) * (c.rows() - 1)) {
    return "vertical_alive does not hold columns * (rows - 1) flags";
  }
  return {};
}

// slot(): a bijection from the grid onto the storage, each row in its own C slots, its even
// columns from slot(r, 0) on and its odd ones from slot(r, 1) on, one slot apart (so each
// color set's row is a contiguous run); and the same for the link flags' slots.
std::string layout_problem(const Cloth& c) {
  const std::size_t columns = static_cast<std::size_t>(c.columns());
  std::vector<std::uint8_t> taken(c.particle_count(), 0);
  for (int r = 0; r < c.rows(); ++r) {
    for (int col = 0; col < c.columns(); ++col) {
      const std::size_t s = c.slot(r, col);
      if (s / columns != static_cast<std::size_t>(r)) return particle(r, col) + " is stored outside its row";
      if (taken[s]++ != 0) return particle(r, col) + " shares slot " + std::to_string(s) + " with another";
      if (s != c.slot(r, col % 2) + static_cast<std::size_t>(col / 2)) {
        return particle(r, col) + " breaks its row's " + (col % 2 == 0 ? "even" : "odd") + " run";
      }
      if (col + 1 < c.columns()) {
        const std::size_t h = c.horizontal_link_slot(r, col);
        if (h >= c.horizontal_alive.size() ||
            h != c.horizontal_link_slot(r, col % 2) + static_cast<std::size_t>(col / 2)) {
          return "the horizontal link right of " + particle(r, col) + " is not in its row's run of flags";
        }
      }
      if (r + 1 < c.rows() && c.vertical_link_slot(r, col) != s) {
        return "the vertical link below " + particle(r, col) + " is not at its upper end's slot";
      }
    }
  }
  return {};
}

std::string masses_problem(const Cloth& c) {
  std::size_t pinned = 0;
  for (int r = 0; r < c.rows(); ++r) {
    bool row_pinned = false;
    for (int col = 0; col < c.columns(); ++col) {
      const float w = c.inv_mass[c.slot(r, col)];
      if (w != 0.0f && w != 1.0f) return particle(r, col) + " has an inverse mass neither 0 nor 1";
      if (w == 0.0f) {
        ++pinned;
        row_pinned = true;
      }
    }
    if (row_pinned != c.row_has_pin(r)) {
      return "row " + std::to_string(r) +
             (row_pinned ? " holds a pinned particle but is marked pinless (relaxation would move it)"
                         : " is marked as holding a pin but holds none");
    }
  }
  if (pinned != c.pinned_count()) return "pinned_count() differs from the particles of inverse mass 0";
  return {};
}

// The ends of every link of one color set, in the order the relaxation solves them.
template <class F>
void for_set_links(const Cloth& c, LinkSet set, F&& f) {
  const int columns = c.columns(), rows = c.rows();
  switch (set) {
    case LinkSet::horizontal_even:
    case LinkSet::horizontal_odd: {
      const int first = set == LinkSet::horizontal_even ? 0 : 1;
      for (int r = 0; r < rows; ++r) {
        for (int col = first; col + 1 < columns; col += 2) f(r, col, r, col + 1);
      }
      break;
    }
    case LinkSet::vertical_even:
    case LinkSet::vertical_odd:
      for (int r = set == LinkSet::vertical_even ? 0 : 1; r + 1 < rows; r += 2) {
        for (int col = 0; col < columns; ++col) f(r, col, r + 1, col);
      }
      break;
  }
}

// Links of one set share no particle: what lets a set run as one vector sweep, split
// anywhere across threads.
std::string link_sets_problem(const Cloth& c) {
  static constexpr const char* kNames[] = {"horizontal even", "horizontal odd", "vertical even", "vertical odd"};
  std::size_t links = 0;
  std::vector<std::uint8_t> touched(c.particle_count());
  for (const LinkSet set :
       {LinkSet::horizontal_even, LinkSet::horizontal_odd, LinkSet::vertical_even, LinkSet::vertical_odd}) {
    std::fill(touched.begin(), touched.end(), 0);
    std::string problem;
    for_set_links(c, set, [&](int ra, int ca, int rb, int cb) {
      ++links;
      for (const auto& [r, col] : {std::pair{ra, ca}, std::pair{rb, cb}}) {
        if (touched[c.slot(r, col)]++ != 0 && problem.empty()) {
          problem = particle(r, col) + " is in two links of the " + kNames[static_cast<int>(set)] + " set";
        }
      }
    });
    if (!problem.empty()) return problem;
  }
  if (links != c.link_count()) return "the color sets do not hold every link once";
  return {};
}

}  // namespace

std::string Cloth::problem() const {
  if (std::string p = sizes_problem(*this); !p.empty()) return p;
  if (row_has_pin_.size() != static_cast<std::size_t>(rows_)) return "the rows' pin flags are not one per row";
  for (const auto check : {layout_problem, masses_problem, link_sets_problem}) {
    if (std::string p = check(*this); !p.empty()) return p;
  }
  return {};
}

std::size_t Cloth::links_alive() const {
  std::size_t alive = 0;
  for (LinkFlag a : horizontal_alive) alive += a != 0.0f;
  for (LinkFlag a : vertical_alive) alive += a != 0.0f;
  return alive;
}

}  // namespace curtain::sim
