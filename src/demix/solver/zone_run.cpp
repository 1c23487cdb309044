#include "demix/solver/zone_run.hpp"

#include <cmath>

#include "demix/core/error.hpp"

namespace demix {

ZoneRunResult runZones(const Assembly& sample, const MicroMacroParams& material, const std::vector<ZoneSpec>& specs,
                       double duration, const DemControls& c, const TetMesh* mesh, const LoopHooks& hooks) {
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
  runSteps(solver, r.steps, c.samples, c.frames, hooks);
  for (const auto& z : solver.zones()) r.reactions.push_back(z.reaction);
  r.energies = solver.energies();
  return r;
}

}  // namespace demix
