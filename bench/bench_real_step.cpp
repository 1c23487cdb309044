// The real loop, against the memory bandwidth of the machine it runs on.
//
// `triad` measures a STREAM-like triad, a[i] = b[i] + s c[i], over arrays
// far larger than the caches (3 x 64 MB), on 1 and 2 threads: 32 bytes
// move per element (b and c read, a read for ownership and written back).
//
// `impact` times the step users run: the RC beam's mesh 1 (~21k DEs) with
// the concrete law, contacts and their search, struck at 8.3 m/s (the
// seed's impactor speed) by the DEs under a 100 x 150 mm patch of its top,
// so that links break and contacts form during the timed steps. Each run
// times the same 1,500 steps from the same start, on 1 and 2 threads,
// without and with the strain-rate law of examples/13-beam-impact (rate 0
// and 1), which the impact runs use.
//
// The memory traffic of a link update is counted from the layout: the
// link's own arrays, streamed by the link law (read, and written back where
// it writes) and by the gather (its forces read once per end, through the
// adjacency), plus the DEs' arrays (read by the law, written by the gather,
// read and written by the integration), shared out over the links per DE.
// Contacts are not counted, so the share of the bandwidth bound printed,
// link updates per second x bytes per update / triad bandwidth, is a lower
// bound of the loop's use of memory. The step's parts (Model::profileSteps)
// are printed as ms_<part>.
//   OMP_WAIT_POLICY=PASSIVE ./build/bench/bench_real_step
#include <benchmark/benchmark.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

#include "beam_assembly.hpp"
#include "demix/model/model.hpp"

namespace {

constexpr std::ptrdiff_t kTriadLength = std::ptrdiff_t(1) << 23;  // 64 MB per array

// The best of `repeats` triads [B/s] on `threads` threads.
double triadBandwidth(int threads, int repeats = 10) {
  omp_set_num_threads(threads);
  const std::ptrdiff_t n = kTriadLength;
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
  return best;
}

void triad(benchmark::State& state) {
  const int threads = int(state.range(0));
  double bandwidth = 0;
  for (auto _ : state) bandwidth = std::max(bandwidth, triadBandwidth(threads, 5));
  state.counters["GB_per_s"] = bandwidth / 1e9;
}

// Bytes a link update moves, by the layout (see the header comment).
double bytesPerLinkUpdate(const demix::CohesiveLinks& l, std::size_t des) {
  const double perLink = sizeof(l.ends[0]) + 2.0 * sizeof(l.state[0]) + sizeof(l.shareI[0]) +
                         2.0 * sizeof(l.forces[0]) +                                 // written by the law
                         sizeof(double) * (1 + 1 + 2) + sizeof(std::uint8_t) +       // T, C0, max stretch (rw), broken
                         2.0 * (sizeof(l.forces[0]) + sizeof(l.adjacency[0]));       // gather: both ends
  const double perDe = 3 * sizeof(demix::Vec3) +                                     // law: x, v, omega
                       2 * 2.0 * sizeof(demix::Vec3) +                               // gather: force, torque
                       2 * sizeof(double) + 2 * sizeof(demix::Vec3) +                // integrate: m, I, F, T
                       3 * 2.0 * sizeof(demix::Vec3);                                // and x, v, omega (rw)
  return perLink + perDe * double(des) / double(l.size());
}

void impact(benchmark::State& state) {
  const int threads = int(state.range(0));
  const bool rateLaw = state.range(1) != 0;
  omp_set_num_threads(threads);
  const demix::MicroMacroParams elastic{30e9, 0.21, 3.88, 2.27, 2.27};  // examples/09's calibration
  demix::Particles p = demix::Particles::fromAssembly(bench::beamMesh1(), 2400);
  demix::CohesiveLinks l = demix::createLinks(p, 1.2, elastic);
  demix::StrainRateLaw law;  // fitted to CEB-FIP (docs/validation.md)
  if (rateLaw) law = {true, 1e-5, 30, 0.03, 1.0 / 3, 0.01};
  demix::enableFracture(l, p, {5.8e6, 21.86e6, 0.2618, 5.82}, law, 0.2618);
  std::size_t struck = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const demix::Vec3& x = p.position[i];
    if (std::abs(x.x() - 0.65) < 0.05 && x.z() > 0.17) p.velocity[i] = demix::Vec3(0, 0, -8.3), ++struck;
  }
  const double links = double(l.size()), des = double(p.size());
  const double bytes = bytesPerLinkUpdate(l, p.size());
  demix::Model m(std::move(p), std::move(l), {});
  m.enableContacts({elastic, 0.2679, 0.7e-3});
  m.decideTimeStep(0, 0.5);
  const double bandwidth = triadBandwidth(threads);  // measured now, beside the loop it bounds
  omp_set_num_threads(threads);
  m.profileSteps(true);
  const auto t0 = std::chrono::steady_clock::now();
  for (auto _ : state) m.step();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double rate = links * double(state.iterations()) / seconds;
  state.counters["DEs"] = des;
  state.counters["struck_DEs"] = double(struck);
  state.counters["broken_links"] = double(m.links().fracture.n_broken());
  state.counters["contacts"] = double(m.contacts()->n_active());
  state.counters["link_updates_per_s"] = rate;
  state.counters["per_core"] = rate / threads;
  state.counters["bytes_per_update"] = bytes;
  state.counters["triad_GB_per_s"] = bandwidth / 1e9;
  state.counters["share_of_bound"] = rate * bytes / bandwidth;
  const demix::Model::StepProfile profile = m.stepProfile();  // where the step goes [ms]
  for (const auto& [part, s] : profile.seconds) state.counters["ms_" + part] = 1e3 * s / double(profile.steps);
}

}  // namespace

BENCHMARK(triad)->ArgName("threads")->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(impact)->ArgNames({"threads", "rate"})->ArgsProduct({{1, 2}, {0, 1}})->UseRealTime()->Unit(benchmark::kMillisecond)->Iterations(1500);
BENCHMARK_MAIN();
