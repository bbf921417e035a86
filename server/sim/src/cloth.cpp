#include "curtain/sim/cloth.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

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

Cloth::Cloth(const ClothDef& def, const WorldDef& world, float gravity_h2)
    : columns_(def.columns),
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
}

std::size_t Cloth::links_alive() const {
  std::size_t alive = 0;
  for (LinkFlag a : horizontal_alive) alive += a != 0.0f;
  for (LinkFlag a : vertical_alive) alive += a != 0.0f;
  return alive;
}

}  // namespace curtain::sim
