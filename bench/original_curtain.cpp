// The original Curtain's simulation, as BlueThen's Processing sketch ("Curtain", July 2011)
// runs it, for docs/performance.md's comparison. Written here from the algorithm, object by object
// as the sketch is: every particle an object owning a list of its links (to the left and
// up), relaxed in particle order with the walls and the pin reset inside each particle's
// solve, then integrated with the sketch's 0.5·a·dt² term and damping. Its quirks are
// kept (a torn link's correction still applies; removing a link skips the next one in
// that pass), since they are part of what it costs.
//
// Usage: curtain_original_bench [--grid WxH] [--iterations K] [--steps N]
// Prints `original,W,H,K,N,ns_per_step,ns_per_link_iter`, the line `curtain bench` prints,
// on the same schedule: a flat cloth of W×H particles, top row pinned, rest length 5,
// gravity 980 (entering as 0.5·a·dt²), h = 16 ms, 10 warm-up steps, then 5 timed blocks
// of N steps (default max(10, 1300000 / links)); the median block is reported.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

namespace {

constexpr float kRest = 5.0f;
constexpr float kTearDistance = 50.0f;
constexpr float kGravity = 980.0f;
constexpr float kMass = 1.0f;
constexpr float kDamping = 20.0f;
constexpr float kStepSeconds = 0.016f;

struct Particle;

struct Link {
  Particle* a;
  Particle* b;
  float rest;
};

struct Particle {
  float x, y, last_x, last_y, acc_x = 0.0f, acc_y = 0.0f;
  bool pinned = false;
  float pin_x = 0.0f, pin_y = 0.0f;
  std::vector<Link> links;  // owned by this particle, as in the sketch
};

struct World {
  float width, height;
};

// One link: mass-weighted (equal masses: half each) projection to the rest length. Over
// the tear distance the link leaves its owner's list, and its correction still applies.
// Returns true when it was removed.
bool solve(Particle& owner, std::size_t index) {
  Link& l = owner.links[index];
  Particle& a = *l.a;
  Particle& b = *l.b;
  const float dx = a.x - b.x, dy = a.y - b.y;
  const float d = std::sqrt(dx * dx + dy * dy);
  const float difference = (l.rest - d) / d;
  const bool torn = d > kTearDistance;
  a.x += dx * 0.5f * difference;
  a.y += dy * 0.5f * difference;
  b.x -= dx * 0.5f * difference;
  b.y -= dy * 0.5f * difference;
  if (torn) owner.links.erase(owner.links.begin() + static_cast<std::ptrdiff_t>(index));
  return torn;
}

void solve_constraints(Particle& p, const World& w) {
  // Indexing on, as the sketch does: a removal shifts the next link into this index,
  // and the loop's ++ skips it.
  for (std::size_t i = 0; i < p.links.size(); ++i) solve(p, i);
  if (p.y < 1.0f) p.y = 2.0f - p.y;
  if (p.y > w.height - 1.0f) p.y = 2.0f * (w.height - 1.0f) - p.y;
  if (p.x < 1.0f) p.x = 2.0f - p.x;
  if (p.x > w.width - 1.0f) p.x = 2.0f * (w.width - 1.0f) - p.x;
  if (p.pinned) {
    p.x = p.pin_x;
    p.y = p.pin_y;
  }
}

void integrate(Particle& p) {
  p.acc_y += kMass * kGravity / kMass;
  const float vx = p.x - p.last_x, vy = p.y - p.last_y;
  p.acc_x -= vx * (kDamping / kMass);
  p.acc_y -= vy * (kDamping / kMass);
  const float half_dt2 = 0.5f * kStepSeconds * kStepSeconds;
  const float next_x = p.x + vx + p.acc_x * half_dt2;
  const float next_y = p.y + vy + p.acc_y * half_dt2;
  p.last_x = p.x;
  p.last_y = p.y;
  p.x = next_x;
  p.y = next_y;
  p.acc_x = p.acc_y = 0.0f;
}

struct Curtain {
  World world;
  std::vector<Particle> particles;  // row-major; never resized after the links point in

  Curtain(int w, int h)
      : world{1.6f * static_cast<float>(w - 1) * kRest + 2.0f,
              (480.0f / 280.0f) * static_cast<float>(h - 1) * kRest + 25.0f},
        particles(static_cast<std::size_t>(w) * static_cast<std::size_t>(h)) {
    const float left = world.width / 2.0f - static_cast<float>(w - 1) * kRest / 2.0f;
    for (int r = 0; r < h; ++r) {
      for (int c = 0; c < w; ++c) {
        Particle& p = particles[static_cast<std::size_t>(r * w + c)];
        p.x = p.last_x = left + static_cast<float>(c) * kRest;
        p.y = p.last_y = 25.0f + static_cast<float>(r) * kRest;
        if (c > 0) p.links.push_back(Link{&p, &particles[static_cast<std::size_t>(r * w + c - 1)], kRest});
        if (r > 0) p.links.push_back(Link{&p, &particles[static_cast<std::size_t>((r - 1) * w + c)], kRest});
        if (r == 0) {
          p.pinned = true;
          p.pin_x = p.x;
          p.pin_y = p.y;
        }
      }
    }
  }

  void step(int iterations) {
    for (int k = 0; k < iterations; ++k) {
      for (Particle& p : particles) solve_constraints(p, world);
    }
    for (Particle& p : particles) integrate(p);
  }

  long long links() const {
    long long n = 0;
    for (const Particle& p : particles) n += static_cast<long long>(p.links.size());
    return n;
  }
};

bool parse_grid(const char* text, int& w, int& h) {
  return std::sscanf(text, "%dx%d", &w, &h) == 2 && w >= 2 && h >= 2 && w <= 4096 && h <= 4096;
}

}  // namespace

int main(int argc, char** argv) {
  int w = 256, h = 256, iterations = 3, steps = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const bool has_value = i + 1 < argc;
    if (arg == "--grid" && has_value && parse_grid(argv[i + 1], w, h)) {
      ++i;
    } else if (arg == "--iterations" && has_value && (iterations = std::atoi(argv[i + 1])) >= 1 && iterations <= 1000) {
      ++i;
    } else if (arg == "--steps" && has_value && (steps = std::atoi(argv[i + 1])) >= 1) {
      ++i;
    } else {
      std::fprintf(stderr, "usage: curtain_original_bench [--grid WxH] [--iterations K] [--steps N]\n");
      return 2;
    }
  }
  Curtain curtain(w, h);
  const long long links = curtain.links();
  if (steps == 0) steps = static_cast<int>(std::max(10LL, 1300000LL / links));
  for (int i = 0; i < 10; ++i) curtain.step(iterations);
  std::vector<double> blocks;
  for (int b = 0; b < 5; ++b) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < steps; ++i) curtain.step(iterations);
    const auto t1 = std::chrono::steady_clock::now();
    blocks.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count() / steps);
  }
  std::sort(blocks.begin(), blocks.end());
  std::printf("original,%d,%d,%d,%d,%.1f,%.3f\n", w, h, iterations, steps, blocks[2],
              blocks[2] / (static_cast<double>(links) * iterations));
  std::fprintf(stderr, "# original %dx%d K=%d: links %lld -> %lld live\n", w, h, iterations, links, curtain.links());
  return 0;
}
