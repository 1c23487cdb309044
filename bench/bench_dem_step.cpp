// Throughput of one full DEM time step (link forces, torques, integration)
// on the seed's beam assemblies: Rmax 10.5 / Rmin 3.5 mm (~21k DEs) and
// Rmax 7.9 / Rmin 2.6 mm (~50k DEs), links at 1.2 (R_I + R_J), on 1 and 2
// threads.
//   ./build/bench/bench_dem_step
// Counters: DEs, links per DE, link updates per second (total and per core).
#include <benchmark/benchmark.h>
#include <omp.h>

#include <map>

#include "demix/dem/time_step.hpp"
#include "demix/mesh/gmsh_mesher.hpp"
#include "demix/packing/sphere_padder.hpp"
#include "demix/model/model.hpp"

namespace {

const demix::Assembly& beam(int rmax, int rmin) {
  static std::map<std::pair<int, int>, demix::Assembly> cache;
  auto key = std::make_pair(rmax, rmin);
  if (!cache.count(key)) {
    demix::ShapeSpec s;
    s.size = {1.3, 0.15, 0.2};
    demix::PaddingParams p;
    p.rmax = rmax * 1e-4;
    p.rmin = rmin * 1e-4;
    cache[key] = demix::padMesh(demix::meshShape(s, 4.0 * (p.rmin + p.rmax)), p);
  }
  return cache[key];
}

void step(benchmark::State& state) {
  const int threads = int(state.range(2));
  omp_set_num_threads(threads);
  const auto& a = beam(int(state.range(0)), int(state.range(1)));
  demix::Particles p = demix::Particles::fromAssembly(a, 2400);
  demix::CohesiveLinks l = demix::createLinks(p, 1.2, {30e9, 0.2, 4.0, 1.0, 1.0});
  for (std::size_t i = 0; i < p.size(); ++i) p.velocity[i] = demix::Vec3(1e-3 * (i % 7), -1e-3 * (i % 5), 1e-3 * (i % 3));
  const double links = double(l.size()), des = double(p.size());
  demix::Model solver(std::move(p), std::move(l), {});
  solver.decideTimeStep(0, 0.5);
  solver.run(20);  // warm up
  for (auto _ : state) solver.step();
  state.counters["DEs"] = des;
  state.counters["links_per_DE"] = 2 * links / des;
  state.counters["link_updates_per_s"] = benchmark::Counter(links, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["per_core"] = benchmark::Counter(links / threads, benchmark::Counter::kIsIterationInvariantRate);
}

}  // namespace

BENCHMARK(step)
    ->ArgNames({"rmax", "rmin", "threads"})
    ->Args({105, 35, 1})
    ->Args({105, 35, 2})
    ->Args({79, 26, 1})
    ->Args({79, 26, 2})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond)
    ->MinTime(2.0);
BENCHMARK_MAIN();
