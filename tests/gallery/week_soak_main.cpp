// curtain_week_soak DAYS SESSIONS_DIR WORK_DIR: the soak of week_soak.hpp for DAYS simulated
// days (a fraction runs part of the first), its report on stdout and a line per simulated
// day on stderr. Exits 1 when a promise is broken, 2 when it cannot start.
// bench/week_soak.sh runs it.
#include <cstdio>
#include <cstdlib>
#include <string>

#include "week_soak.hpp"

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: %s DAYS SESSIONS_DIR WORK_DIR\n", argv[0]);
    return 2;
  }
  using namespace curtain::soak;
  const double days = std::atof(argv[1]);
  if (!(days > 0.0)) {
    std::fprintf(stderr, "DAYS must be a positive number, not %s\n", argv[1]);
    return 2;
  }
  SoakOptions options;
  options.duration_ns = static_cast<std::int64_t>(days * static_cast<double>(kDayNs));
  options.sessions_dir = argv[2];
  options.work_dir = argv[3];
  std::int64_t days_told = 0;
  options.sampled = [&days_told](const Sample& s) {
    if (s.sim_ns / kDayNs == days_told) return;
    days_told = s.sim_ns / kDayNs;
    std::fprintf(stderr,
                 "day %lld done after %.1f s of wall time: RSS %ld KiB, heap in use %ld KiB (main arena %ld KiB), %llu "
                 "recordings of %llu bytes\n",
                 static_cast<long long>(s.sim_ns / kDayNs), s.wall_s, s.rss_kib, s.heap_kib, s.arena_kib,
                 static_cast<unsigned long long>(s.files), static_cast<unsigned long long>(s.bytes));
  };
  SoakReport report;
  std::string error;
  if (!run_soak(options, report, error)) {
    std::fprintf(stderr, "the soak cannot start: %s\n", error.c_str());
    return 2;
  }
  std::fputs(describe(report).c_str(), stdout);
  // The bounds on memory growth the ctest uses too (tests/gallery/week_soak_test.cpp).
  const auto broken = broken_promises(report, 1024, 64);
  for (const std::string& line : broken) std::printf("BROKEN: %s\n", line.c_str());
  std::printf("crashes: 0; %s\n", broken.empty() ? "every promise holds" : "promises broken (above)");
  return broken.empty() ? 0 : 1;
}
