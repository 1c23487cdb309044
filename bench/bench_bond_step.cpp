// What the steel-concrete bond costs in a step of the RC beam: the beam's
// mesh 1 (Rmax 10.5 / Rmin 3.5 mm, ~21k DEs) with the concrete law, its
// four rebars (2 HA12 at the bottom, 2 HA8 at the top, 30 mm cover, 1 cm
// elements) as FE bars in contact with the DEs, with and without their
// bond links (the laws identified on the pull-outs), on 1 and 2 threads.
// The bond's share is the difference of the two times over the time
// without it (the target: under 10 %).
//   ./build/bench/bench_bond_step
#include <benchmark/benchmark.h>
#include <omp.h>

#include <string>

#include "beam_assembly.hpp"
#include "demix/coupling/bond_links.hpp"
#include "demix/fem/fe_model.hpp"
#include "demix/model/model.hpp"

namespace {

demix::FeModel rebars() {
  demix::FeModel fe;
  demix::FeMaterial steel;
  steel.density = 7850;
  steel.young = 210e9;
  steel.poisson = 0.3;
  steel.yield = 500e6;
  const int m = fe.addMaterial(steel, "bench");
  for (int k : {0, 1}) {
    const double y = k ? 0.11 : 0.04;
    fe.addBar("bottom_" + std::to_string(k), {demix::Vec3(0.01, y, 0.036), demix::Vec3(1.29, y, 0.036)}, 0.012, 0.01, m);
    fe.addBar("top_" + std::to_string(k), {demix::Vec3(0.01, y, 0.166), demix::Vec3(1.29, y, 0.166)}, 0.008, 0.01, m);
  }
  return fe;
}

void step(benchmark::State& state) {
  const bool bonded = state.range(0) != 0;
  const int threads = int(state.range(1));
  omp_set_num_threads(threads);
  const demix::MicroMacroParams elastic{30e9, 0.2, 3.88, 2.27, 2.27};
  demix::Particles p = demix::Particles::fromAssembly(bench::beamMesh1(), 2400);
  demix::CohesiveLinks l = demix::createLinks(p, 1.2, elastic);
  demix::enableFracture(l, p, {5.8e6, 21.9e6, 0.2618, 5.8});
  for (std::size_t i = 0; i < p.size(); ++i) p.velocity[i] = demix::Vec3(1e-3 * (i % 7), -1e-3 * (i % 5), 1e-3 * (i % 3));
  demix::Model m(std::move(p), std::move(l), {});
  m.enableContacts({elastic, 0.2679, 0.7e-3});
  m.attachFem(rebars(), elastic, 0.2679);
  if (bonded) {  // the laws identified on the pull-outs (examples/11): lambda_a 2 for HA12, 4 for HA8
    demix::BondParams b;
    b.interactionFactor = 2.0;
    b.bars = {"bottom_0", "bottom_1"};
    b.envelope = demix::BondSlipEnvelope::modelCode2010(25e6, demix::BondConfinement::Confined,
                                                        demix::BondCondition::Good, 7e-3);
    b.slipStiffness = b.normalStiffness = 2e11;
    b.tensileStrength = 3e6;
    b.compressiveStrength = 60e6;
    demix::BondParams top = b;
    top.interactionFactor = 4.0;
    top.bars = {"top_0", "top_1"};
    m.attachBond({b, top});
  }
  m.decideTimeStep(0, 0.5);
  m.run(20);  // warm up
  for (auto _ : state) m.step();
  state.counters["DEs"] = double(m.particles().size());
  state.counters["bond_links"] = bonded ? double(m.bond()->size()) : 0.0;
}

}  // namespace

BENCHMARK(step)->ArgNames({"bond", "threads"})->Args({0, 1})->Args({1, 1})->Args({0, 2})->Args({1, 2})
    ->UseRealTime()->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK_MAIN();
