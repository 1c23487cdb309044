// The real loop, against the memory bandwidth of the machine it runs on.
//
// `triad` measures a STREAM-like triad (memory_bound.hpp) on 1 and 2 threads.
//
// `impact` times the step users run: the RC beam's mesh 1 (~21k DEs) with
// the concrete law, contacts and their search, struck at 8.3 m/s (the
// seed's impactor speed) by the DEs under a 100 x 150 mm patch of its top,
// so that links break and contacts form during the timed steps. Each run
// times the same 1,500 steps from the same start, on 1 and 2 threads,
// without and with the strain-rate law of examples/13-beam-impact (rate 0
// and 1), which the impact runs use.
//
// The memory traffic of a link update is counted from the layout
// (memory_bound.hpp). Contacts are not counted, so the share of the
// bandwidth bound printed, link updates per second x bytes per update /
// triad bandwidth, is a lower bound of the loop's use of memory. The step's parts (Model::profileSteps)
// are printed as ms_<part>, and the shares of the link law and of the
// gather alone, their bytes over their own time, as share_<part>.
//   OMP_WAIT_POLICY=PASSIVE ./build/bench/bench_real_step
#include <benchmark/benchmark.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>
#include <vector>

#include "beam_assembly.hpp"
#include "memory_bound.hpp"
#include "demix/model/model.hpp"

namespace {

void triad(benchmark::State& state) {
  const int threads = int(state.range(0));
  double bandwidth = 0;
  for (auto _ : state) bandwidth = std::max(bandwidth, bench::triadBandwidth(threads, 5));
  state.counters["GB_per_s"] = bandwidth / 1e9;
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
  const bench::LinkUpdateBytes bytes = bench::bytesPerLinkUpdate(l, p.size());
  demix::Model m(std::move(p), std::move(l), {});
  m.enableContacts({elastic, 0.2679, 0.7e-3});
  m.decideTimeStep(0, 0.5);
  const double bandwidth = bench::triadBandwidth(threads);  // measured now, beside the loop it bounds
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
  state.counters["bytes_per_update"] = bytes.total();
  state.counters["triad_GB_per_s"] = bandwidth / 1e9;
  state.counters["share_of_bound"] = rate * bytes.total() / bandwidth;
  const demix::Model::StepProfile profile = m.stepProfile();  // where the step goes [ms]
  for (const auto& [part, s] : profile.seconds) state.counters["ms_" + part] = 1e3 * s / double(profile.steps);
  // The same share for the law and the gather alone, over their own time.
  auto share = [&](const std::string& part, double partBytes) {
    for (const auto& [name, s] : profile.seconds)
      if (name == part) state.counters["share_" + part] = links * partBytes / (s / double(profile.steps)) / bandwidth;
  };
  share("cohesive_links", bytes.law);
  share("gather", bytes.gather);
}

}  // namespace

BENCHMARK(triad)->ArgName("threads")->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(impact)->ArgNames({"threads", "rate"})->ArgsProduct({{1, 2}, {0, 1}})->UseRealTime()->Unit(benchmark::kMillisecond)->Iterations(1500);
BENCHMARK_MAIN();
