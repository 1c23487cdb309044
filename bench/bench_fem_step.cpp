// Throughput of one FE step (internal forces + integration) for the two
// element kinds, on 1 and 2 threads:
//   bars:   10,000 fibre beam elements (32 fibres x 3 Gauss points each);
//   solids: a structured box of 192,000 corotational tets.
//   ./build/bench/bench_fem_step
// Counter: element updates per second.
#include <benchmark/benchmark.h>
#include <omp.h>

#include "demix/fem/fe_model.hpp"
#include "demix/mesh/gmsh_mesher.hpp"

namespace {

demix::FeMaterial steel() {
  demix::FeMaterial m;
  m.yield = 500e6;
  m.tangent = 2e9;
  return m;
}

void run(benchmark::State& state, demix::FeModel& fe) {
  omp_set_num_threads(int(state.range(0)));
  for (std::size_t i = 0; i < fe.nodes.size(); ++i) fe.nodes.velocity[i] = demix::Vec3(1e-3 * (i % 7), -1e-3 * (i % 5), 1e-3 * (i % 3));
  const double dt = 0.5 * fe.criticalTimeStep();
  for (auto _ : state) {
    fe.computeForces();
    fe.integrate(fe.time(), dt);
  }
  const double elements = double(fe.beams.size() + fe.solids.size());
  state.counters["elements"] = elements;
  state.counters["element_updates_per_s"] = benchmark::Counter(elements * double(state.iterations()), benchmark::Counter::kIsRate);
}

void bars(benchmark::State& state) {
  demix::FeModel fe;
  const int mat = fe.addMaterial(steel(), "bench");
  fe.addBar("bar", {demix::Vec3(0, 0, 0), demix::Vec3(100, 0, 0)}, 0.012, 0.01, mat);
  run(state, fe);
}

void solids(benchmark::State& state) {
  demix::ShapeSpec s;
  s.size = {0.4, 0.1, 0.1};
  s.structured = true;
  demix::FeModel fe;
  const int mat = fe.addMaterial(steel(), "bench");
  fe.addSolid("block", demix::meshShape(s, 0.005), mat, false);
  run(state, fe);
}

}  // namespace

BENCHMARK(bars)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(solids)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_MAIN();
