#include "demix/solver/zone_run.hpp"

#include <cmath>

#include <algorithm>

#include "demix/analysis/fragments.hpp"
#include "demix/core/error.hpp"

namespace demix {

ZoneRunResult runZones(const Assembly& sample, const MicroMacroParams& material, const std::vector<ZoneSpec>& specs,
                       const std::vector<Platen>& platens, double duration, const DemControls& c, const TetMesh* mesh,
                       const LoopHooks& hooks) {
  if (!(duration > 0)) throw InputError("loading.duration must be positive for zone loading");
  DemSetup setup = prepareDem(sample, material, c);
  std::vector<Zone> zones;
  for (const auto& s : specs) zones.push_back(makeZone(s, setup.particles, mesh));
  ZoneRunResult r;
  for (const auto& z : zones) {
    r.zoneNames.push_back(z.name);
    r.zoneSizes.push_back(z.members.size());
  }
  r.timeStep = setup.timeStep;
  r.criticalTimeStep = setup.critical.critical;
  r.particles = setup.particles.size();
  r.links = setup.links.size();
  r.steps = std::max(1L, long(std::ceil(duration / setup.timeStep)));
  DemSolver solver(std::move(setup.particles), std::move(setup.links), std::move(zones), setup.timeStep);
  if (setup.contacts) solver.enableContacts(*setup.contacts);
  for (const auto& w : platens) solver.addPlaten(w, material);
  runSteps(solver, r.steps, c.samples, c.frames, hooks);
  for (const auto& z : solver.zones()) r.reactions.push_back(z.reaction);
  for (const auto& w : solver.platens()) {
    Platen light = w;  // without the per-DE arrays
    light.stiffness.clear();
    light.shear.clear();
    light.force.clear();
    r.platens.push_back(std::move(light));
  }
  r.energies = solver.energies();
  if (solver.links().fracture.enabled) {
    r.brokenLinks = solver.links().fracture.n_broken();
    Fragments f = findFragments(solver.links(), solver.particles().mass);
    r.fragments = f.n_fragments();
    for (std::size_t k = 0; k < std::min<std::size_t>(5, f.size.size()); ++k) r.largestFragments.push_back(f.size[k]);
  }
  return r;
}

}  // namespace demix
