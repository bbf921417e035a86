// The cloth's hot state: flat structure-of-arrays, laid out so that every relaxation
// color set is a run of contiguous, independent links.
//
// Layout. Particle (row r, column c) is stored at r·C + slot(c), where even columns come
// first in each row and odd columns after them: slot(c) = c/2 for even c, E + c/2 for odd
// c, with E = ceil(C/2). Then
//   horizontal links (r,2k)–(r,2k+1)   read slots [k] and [E+k]       : contiguous
//   horizontal links (r,2k+1)–(r,2k+2) read slots [E+k] and [k+1]     : contiguous
//   vertical links (r,j)–(r+1,j)       read row r and row r+1, slot j : contiguous
// so each set vectorises with plain loads and stores and no shuffles. Everything outside
// the sim (hash, state file, renderer) sees the logical row-major order through the
// accessors below.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "curtain/sim/sim_def.hpp"

namespace curtain::sim {

// A link's alive flag: 1 alive, 0 torn. A float, not a byte, so the relaxation loops
// run at the positions' vector width (bytes made GCC pick 64-lane loops with long scalar
// tails; measured 0.42 vs 0.30 ns per link and pass at 256×256).
using LinkFlag = float;

// The four color sets, in the order they are solved in every relaxation pass.
enum class LinkSet : std::uint8_t { horizontal_even, horizontal_odd, vertical_even, vertical_odd };

class Cloth {
 public:
  // Builds the cloth at rest in the world box. `gravity_h2` is gravity·h² in px (the
  // per-substep velocity gain), used to start every free particle with zero velocity.
  // Rows are cloth_rows(cloth, world): in the floor pin modes the bottom row's rest y is
  // floor_line(world) exactly and the rows above are spread evenly up to cloth.top.
  Cloth(const ClothDef& cloth, const WorldDef& world, float gravity_h2);

  int columns() const { return columns_; }
  int rows() const { return rows_; }
  std::size_t particle_count() const { return x.size(); }
  std::size_t link_count() const { return horizontal_alive.size() + vertical_alive.size(); }
  std::size_t horizontal_link_count() const { return horizontal_alive.size(); }
  std::size_t pinned_count() const { return pinned_count_; }

  // Storage index of logical particle (r, c).
  std::size_t slot(int r, int c) const {
    return static_cast<std::size_t>(r) * columns_ + (c & 1 ? even_count_ + c / 2 : c / 2);
  }
  int even_count() const { return even_count_; }

  // Storage index of logical horizontal link (r, c)–(r, c+1) in horizontal_alive, and of
  // vertical link (r, c)–(r+1, c) in vertical_alive.
  std::size_t horizontal_link_slot(int r, int c) const {
    return static_cast<std::size_t>(r) * (columns_ - 1) + (c & 1 ? columns_ / 2 + c / 2 : c / 2);
  }
  std::size_t vertical_link_slot(int r, int c) const { return slot(r, c); }

  // True when row r holds at least one pinned particle. Relaxation uses the cheaper
  // unweighted kernel for links whose rows have no pins.
  bool row_has_pin(int r) const { return row_has_pin_[static_cast<std::size_t>(r)] != 0; }

  std::size_t links_alive() const;
  float spacing() const { return spacing_; }

  // What is wrong with the structure the step relies on; empty when nothing. Every array
  // has the length the grid gives; inverse masses are 0 (pinned) or 1, and the pin count
  // and the rows' pin flags agree with them (relaxation runs the unweighted kernel, which
  // moves both ends, on rows without pins); slot() puts each row's even and odd columns in
  // two contiguous runs; and each color set's links, in storage order, are contiguous
  // runs whose links share no particle with another link of the set. O(particles). The
  // constructor validates it in builds with the sim's checks (assert.hpp).
  std::string problem() const;

  // Hot state, storage order. Public on purpose: the stages in step.cpp are the only
  // writers, and they are the reason this layout exists.
  std::vector<float> x, y;            // position, px
  std::vector<float> prev_x, prev_y;  // position one substep ago, px (Verlet)
  std::vector<float> inv_mass;        // 1 for free particles, 0 for pinned
  std::vector<float> rest_x, rest_y;  // position at rest, px
  // 1 = alive, 0 = torn. Torn links are never solved again.
  std::vector<LinkFlag> horizontal_alive;  // (C-1)·R, per row: even links, then odd
  std::vector<LinkFlag> vertical_alive;    // C·(R-1), same slots as row r's particles

 private:
  int columns_;
  int rows_;
  int even_count_;
  float spacing_;
  std::size_t pinned_count_ = 0;
  std::vector<std::uint8_t> row_has_pin_;
};

// The rows the floor pin modes derive: as many as fit between cloth.top and the floor line
// at cloth.spacing, floor((floor_line - top) / spacing) + 1. A double, unclamped, so the
// config can refuse a layout with fewer than 2 rows or too many before anything is built.
double floor_mode_rows(const ClothDef& cloth, const WorldDef& world);

// The rows a cloth is built with: cloth.rows, or in a floor pin mode floor_mode_rows()
// (clamped to ClothDef::rows_range; the config refuses anything outside it).
int cloth_rows(const ClothDef& cloth, const WorldDef& world);

// The threads sim.threads asks for. "auto" (StepDef::kAutoThreads): one thread up to
// kAutoThreadsParticles particles, else every hardware thread (`hardware`, taken as at
// least 1), at most StepDef::threads_range.max. The line is where the positions outgrow
// 256 KiB and relaxation turns from set by set (four fork-joins a pass) to banded
// wavefronts (one): below it a second thread measured 0.5-1.5x, above it 1.5-2x
// (docs/performance.md, "Threads"). An explicit count is returned as it is.
inline constexpr long long kAutoThreadsParticles = 32'768;
int auto_threads(const SimDef& def, int hardware);

// True when logical column c of a pinned edge is pinned under `pin_every`.
bool edge_column_pinned(int c, int columns, int pin_every);

}  // namespace curtain::sim
