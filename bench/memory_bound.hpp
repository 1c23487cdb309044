#pragma once
// The memory-bandwidth bound that the benchmarks set the link loop against:
// a STREAM-like triad, a[i] = b[i] + s c[i], over arrays far larger than
// the caches (3 x 64 MB), measured in the same program (32 bytes move per
// element: b and c read, a read for ownership and written back), and the
// bytes a link update moves, counted from the layout in the same way: the
// link's own arrays, streamed by the link law (read, and written back where
// it writes) and by the gather (its forces read once per end, through the
// adjacency), plus the DEs' arrays (read by the law, written by the gather,
// read and written by the integration), shared out over the links per DE.
#include <benchmark/benchmark.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "demix/dem/cohesive_links.hpp"

namespace bench {

/// The best of `repeats` triads [B/s] on `threads` threads; the thread
/// count is left as it was.
inline double triadBandwidth(int threads, int repeats = 10) {
  constexpr std::ptrdiff_t n = std::ptrdiff_t(1) << 23;  // 64 MB per array
  const int before = omp_get_max_threads();
  omp_set_num_threads(threads);
  const auto size = static_cast<std::size_t>(n);
  std::vector<double> a(size), b(size), c(size);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < n; ++i) a[i] = 0, b[i] = 1, c[i] = 2;  // first touch by the threads that use them
  double best = 0;
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
#pragma omp parallel for schedule(static)
    for (std::ptrdiff_t i = 0; i < n; ++i) a[i] = b[i] + 3.0 * c[i];
    benchmark::DoNotOptimize(a.data());
    benchmark::ClobberMemory();
    best = std::max(best, 32.0 * double(n) / std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  omp_set_num_threads(before);
  return best;
}

/// Bytes a link update moves, by the step's part that moves them.
struct LinkUpdateBytes {
  double law, gather, integrate;
  double total() const { return law + gather + integrate; }
};

inline LinkUpdateBytes bytesPerLinkUpdate(const demix::CohesiveLinks& l, std::size_t des) {
  const double perDe = double(des) / double(l.size());
  const double law = sizeof(l.ends[0]) + 2.0 * sizeof(l.state[0]) + sizeof(l.shareI[0]) +
                     2.0 * sizeof(l.forces[0]) +                                      // written
                     sizeof(double) * (1 + 1 + 2) + sizeof(std::uint8_t) +            // T, C0, max stretch (rw), broken
                     perDe * 3 * sizeof(demix::Vec3);                                 // x, v, omega
  const double gather = 2.0 * (sizeof(l.forces[0]) + sizeof(l.adjacency[0])) +     // both ends
                        perDe * 2 * 2.0 * sizeof(demix::Vec3);                        // force, torque
  const double integrate = perDe * (2 * sizeof(double) + 2 * sizeof(demix::Vec3) +  // m, I, F, T
                                    3 * 2.0 * sizeof(demix::Vec3));                   // and x, v, omega (rw)
  return {law, gather, integrate};
}

}  // namespace bench
