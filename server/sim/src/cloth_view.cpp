#include "curtain/sim/cloth_view.hpp"

namespace curtain::sim {

void capture(const Simulation& sim, ClothView& view, bool want_previous) {
  const Cloth& c = sim.cloth();
  view.columns = c.columns();
  view.rows = c.rows();
  view.world_width = sim.def().world.width;
  view.world_height = sim.def().world.height;
  view.sim_time_ns = sim.time_ns();
  view.links_total = c.link_count();
  view.asleep = sim.asleep();
  view.rest_dx = c.columns() > 1 ? c.rest_x[c.slot(0, 1)] - c.rest_x[c.slot(0, 0)] : 0.0f;
  view.rest_dy = c.rows() > 1 ? c.rest_y[c.slot(1, 0)] - c.rest_y[c.slot(0, 0)] : 0.0f;

  view.influence_radius = sim.def().pointer.influence_radius;
  view.tear_radius = sim.def().pointer.tear_radius;
  view.positions.resize(2 * c.particle_count());
  view.previous.resize(want_previous ? 2 * c.particle_count() : 0);
  std::size_t k = 0;
  for (int r = 0; r < c.rows(); ++r) {
    for (int col = 0; col < c.columns(); ++col) {
      const std::size_t i = c.slot(r, col);
      if (want_previous) {
        view.previous[k] = c.prev_x[i];
        view.previous[k + 1] = c.prev_y[i];
      }
      view.positions[k++] = c.x[i];
      view.positions[k++] = c.y[i];
    }
  }

  view.links.clear();
  const auto C = static_cast<std::uint32_t>(c.columns());
  for (int r = 0; r < c.rows(); ++r) {
    for (int col = 0; col + 1 < c.columns(); ++col) {
      if (c.horizontal_alive[c.horizontal_link_slot(r, col)] == 0.0f) continue;
      const std::uint32_t a = static_cast<std::uint32_t>(r) * C + static_cast<std::uint32_t>(col);
      view.links.push_back(a);
      view.links.push_back(a + 1);
    }
  }
  for (int r = 0; r + 1 < c.rows(); ++r) {
    for (int col = 0; col < c.columns(); ++col) {
      if (c.vertical_alive[c.vertical_link_slot(r, col)] == 0.0f) continue;
      const std::uint32_t a = static_cast<std::uint32_t>(r) * C + static_cast<std::uint32_t>(col);
      view.links.push_back(a);
      view.links.push_back(a + C);
    }
  }

  view.pointers.clear();
  const auto& tracks = sim.pointers().tracks();
  for (std::uint32_t s = 0; s < tracks.size(); ++s) {
    if (tracks[s].active) view.pointers.push_back(PointerMarker{s, tracks[s].x, tracks[s].y, tracks[s].action});
  }
}

}  // namespace curtain::sim
