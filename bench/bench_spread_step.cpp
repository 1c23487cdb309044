// The real loop spread over processes: each process's step, part by part,
// and the share of it spent on the halo.
//
// A block of concrete at the RC beam's mesh-1 DE sizes (Rmax 10.5 mm, Rmin
// 3.5 mm; the beam itself by default, ~21k DEs) with the concrete law, the
// strain-rate law of examples/13-beam-impact and contacts, struck at 8.3 m/s
// (the seed's impactor speed) by the DEs under a patch of its top at
// mid-length, so that links break and contacts form during the timed steps.
// Every process builds the block alike, then the model is spread over them.
// After 20 steps, each times `--steps` more; the first process prints, per
// process, its DEs and links, its step in ms and each part's share, and the
// halo's, then the whole run's throughput and what spreading the model
// anew costs (in steps). Run it on 1 process, then on 2,
// and compare the DE updates per second:
//   OMP_NUM_THREADS=1 build/bench/bench_spread_step --size 1.3 0.15 0.2
//   OMP_NUM_THREADS=1 mpirun -np 2 build/bench/bench_spread_step --size 1.3 0.15 0.2
// --size 2 1 0.925 gives about a million DEs (packing takes minutes).
#include <fmt/core.h>
#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "demix/mesh/gmsh_mesher.hpp"
#include "demix/model/model.hpp"
#include "demix/packing/sphere_padder.hpp"
#include "demix/parallel/communicator.hpp"
#include "demix/parallel/decomposition.hpp"

namespace {

struct Options {
  double size[3] = {1.3, 0.15, 0.2};
  long steps = 300;
};

Options parse(int argc, char** argv) {
  Options o;
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    if (a == "--size" && k + 3 < argc) {
      for (double& s : o.size) s = std::atof(argv[++k]);
    } else if (a == "--steps" && k + 1 < argc) {
      o.steps = std::atol(argv[++k]);
    } else {
      fmt::print(stderr, "usage: bench_spread_step [--size X Y Z (m)] [--steps N]\n");
      std::exit(2);
    }
  }
  return o;
}

int run(const Options& o) {
  using namespace demix;
  const Communicator& world = Communicator::world();
  const bool first = world.rank() == 0;
  ShapeSpec shape;
  shape.size = {o.size[0], o.size[1], o.size[2]};
  PaddingParams padding;
  padding.rmax = 10.5e-3;
  padding.rmin = 3.5e-3;
  const auto t0 = std::chrono::steady_clock::now();
  const Assembly a = padMesh(meshShape(shape, 4.0 * (padding.rmin + padding.rmax)), padding);
  const double packSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  const MicroMacroParams elastic{30e9, 0.21, 3.88, 2.27, 2.27};  // examples/09's calibration
  Particles p = Particles::fromAssembly(a, 2400);
  CohesiveLinks l = createLinks(p, 1.2, elastic);
  const StrainRateLaw law{true, 1e-5, 30, 0.03, 1.0 / 3, 0.01};  // fitted to CEB-FIP (docs/validation.md)
  enableFracture(l, p, {5.8e6, 21.86e6, 0.2618, 5.82}, law, 0.2618);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3& x = p.position[i];
    if (std::abs(x.x() - 0.5 * o.size[0]) < 0.05 && x.z() > o.size[2] - 0.03) p.velocity[i] = Vec3(0, 0, -8.3);
  }
  const double des = double(p.size()), links = double(l.size());
  Model m(std::move(p), std::move(l), {});
  m.enableContacts({elastic, 0.2679, 0.7e-3});
  m.decideTimeStep(0, 0.5);
  m.distribute(world);
  m.run(20);
  m.profileSteps(true);
  const long haloBefore = m.decomposition() ? m.decomposition()->haloBytes : 0;
  const auto t1 = std::chrono::steady_clock::now();
  m.run(o.steps);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();

  // What spreading the model anew costs (Model: past an imbalance, and around checkpoints).
  const auto t2 = std::chrono::steady_clock::now();
  m.asOneProcess([] {});
  const double respread = std::chrono::duration<double>(std::chrono::steady_clock::now() - t2).count();

  // This process's line: DEs owned, links held, halo bytes a step, step [ms], then each part [ms].
  const Model::StepProfile profile = m.stepProfile();
  std::vector<double> mine;
  const Decomposition* d = m.decomposition();
  std::size_t owned = std::size_t(des);
  if (d) {
    owned = 0;
    for (auto [b, e] : d->blocks) owned += e - b;
  }
  mine.push_back(double(owned));
  mine.push_back(double(m.stores().links.size()));
  mine.push_back(d ? double(d->haloBytes - haloBefore) / double(o.steps) : 0.0);
  mine.push_back(1e3 * seconds / double(o.steps));
  for (const auto& part : profile.seconds) mine.push_back(1e3 * part.second / double(profile.steps));
  std::vector<double> all;
  world.allGatherRecords(mine, all);
  m.synchronise(true);  // every link, for the count of the broken
  if (!first) return 0;

  fmt::print("{:.0f} DEs, {:.0f} links, padded in {:.0f} s; {} processes x {} threads; {} steps of {:.3g} s; "
             "{:.0f} links broken by the end\n",
             des, links, packSeconds, world.size(), omp_get_max_threads(), o.steps, m.timeStep(),
             double(m.links().fracture.n_broken()));
  fmt::print("{:>7} {:>9} {:>10} {:>9} {:>9}", "process", "DEs", "links", "halo KB", "step ms");
  for (const auto& part : profile.seconds) fmt::print(" {:>8.8}", part.first);
  fmt::print("\n");
  const std::size_t width = mine.size();
  double slowest = 0;
  for (int r = 0; r < world.size(); ++r) {
    const double* x = &all[std::size_t(r) * width];
    fmt::print("{:>7} {:>9.0f} {:>10.0f} {:>9.1f} {:>9.3f}", r, x[0], x[1], x[2] / 1e3, x[3]);
    for (std::size_t k = 4; k < width; ++k) fmt::print(" {:>7.1f}%", 100 * x[k] / x[3]);
    fmt::print("\n");
    slowest = std::max(slowest, x[3]);
  }
  fmt::print("throughput: {:.3g} DE updates a second ({:.3g} link updates a second)\n", des / (1e-3 * slowest),
             links / (1e-3 * slowest));
  if (world.several())
    fmt::print("spreading the model anew (whole on every process, then cut again): {:.1f} ms, {:.1f} steps; "
               "work imbalance at the last contact list {:.3f}\n",
               1e3 * respread, 1e3 * respread / slowest, m.decomposition()->imbalance);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  demix::startProcesses(argc, argv);
  const int code = run(parse(argc, argv));
  demix::stopProcesses();
  return code;
}
