#include "demix/solver/time_loop.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "demix/core/error.hpp"
#include "demix/core/interrupt.hpp"

namespace demix {

namespace {
// The first particle with a non-finite state, else the fastest one.
int worstParticle(const Particles& p) {
  int worst = 0;
  double vmax = -1;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double v2 = p.velocity[i].squaredNorm();
    if (!std::isfinite(v2 + p.position[i].squaredNorm())) return int(i);
    if (v2 > vmax) {
      vmax = v2;
      worst = int(i);
    }
  }
  return worst;
}
}  // namespace

DemSetup prepareDem(const Assembly& sample, const MicroMacroParams& material, const DemControls& c) {
  validate(material);
  Particles p = Particles::fromAssembly(sample, c.density);
  CohesiveLinks l = createLinks(p, c.interactionRange, material);
  TimeStepEstimate crit = criticalTimeStep(p, l);
  std::optional<ContactParams> contacts;
  if (c.fracture) {
    if (!(c.contactFrictionAngle >= 0 && c.contactFrictionAngle < 1.5707963267948966))
      throw InputError("material.contact_friction_angle must lie in [0, 90) deg");
    if (!(c.contactRestitution >= minContactRestitution() && c.contactRestitution <= 1))
      throw InputError("material.contact_restitution must lie in [" + std::to_string(minContactRestitution()) + ", 1]");
    const double zeta = contactDampingRatio(c.contactRestitution);
    enableFracture(l, p, *c.fracture, c.strainRate, c.contactFrictionAngle, c.rolling, zeta);
    double rmin = 1e300;
    for (double r : p.radius) rmin = std::min(rmin, r);
    contacts = ContactParams{material, std::tan(c.contactFrictionAngle), 0.2 * rmin, c.rolling, zeta};
  }
  return {std::move(p), std::move(l), crit, contacts};
}

long runSteps(Model& solver, long steps, int samples, int frames, const LoopHooks& hooks, double initialEnergy,
              RunCounters* counters) {
  const long sampleEvery = std::max(1L, steps / std::max(1, samples));
  const long frameEvery = frames > 0 ? std::max(1L, steps / frames) : 0;
  const long checkpointEvery = hooks.checkpointEvery > 0 ? hooks.checkpointEvery
                              : hooks.checkpointEveryTime > 0
                                  ? std::max(1L, std::lround(hooks.checkpointEveryTime / solver.timeStep()))
                                  : 0;
  RunCounters local;
  RunCounters& c = counters ? *counters : local;
  int& frame = c.frame;
  // Frames: the state at t = 0, every frameEvery steps, and the end, with no
  // frame closer than half an interval before the end's.
  if (frameEvery && hooks.frame && c.step == 0) hooks.frame(solver, frame++);
  const auto frameNow = [&](long s) { return s == steps || (s % frameEvery == 0 && steps - s >= frameEvery / 2); };
  for (long s = c.step + 1; s <= steps; ++s) {
    if (pendingInterrupt() && hooks.checkpoint) hooks.checkpoint(solver, c);
    checkInterrupt();  // between steps: the state is whole when a signal ends the run
    solver.step();
    c.step = s;
    const bool sampleNow = s % sampleEvery == 0 || s == steps;
    if (sampleNow || s % 1000 == 0) {
      const Energies e = solver.energies();
      const double inside = e.kinetic + e.elastic;
      if (!std::isfinite(inside) || inside > 2.0 * (std::abs(e.work) + initialEnergy) + 1e-9) {
        const int i = worstParticle(solver.particles());
        char msg[320];
        std::snprintf(msg, sizeof msg,
                      "the run went unstable at step %ld (t = %.6g s) near DE %d: energy %.4g J against work %.4g J; "
                      "reduce dem.time_step_safety, or check the imposed motions and forces",
                      s, solver.time(), i, inside, e.work);
        throw std::runtime_error(msg);
      }
      if (sampleNow && hooks.sample) hooks.sample(solver, e);
      if (sampleNow && hooks.stop && hooks.stop()) {
        if (frameEvery && hooks.frame) hooks.frame(solver, frame++);
        return s;
      }
    }
    if (frameEvery && frameNow(s) && hooks.frame) hooks.frame(solver, frame++);
    if (hooks.progress && (s % 256 == 0 || s == steps)) hooks.progress(s, steps, solver.time());
    if (hooks.checkpoint && checkpointEvery > 0 && s % checkpointEvery == 0 && s < steps)
      hooks.checkpoint(solver, c);
  }
  return steps;
}

}  // namespace demix
