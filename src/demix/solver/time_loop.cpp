#include "demix/solver/time_loop.hpp"

#include <algorithm>
#include <cmath>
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
  if (!(c.timeStepSafety > 0 && c.timeStepSafety <= 1))
    throw InputError("dem.time_step_safety must lie in (0, 1], got " + std::to_string(c.timeStepSafety));
  Particles p = Particles::fromAssembly(sample, c.density);
  CohesiveLinks l = createLinks(p, c.interactionRange, material);
  TimeStepEstimate crit = criticalTimeStep(p, l);
  const double dt = c.timeStep > 0 ? c.timeStep : c.timeStepSafety * crit.critical;
  std::optional<ContactParams> contacts;
  if (c.fracture) {
    enableFracture(l, p, *c.fracture, c.strainRate);
    if (!(c.contactFrictionAngle >= 0 && c.contactFrictionAngle < 1.5707963267948966))
      throw InputError("material.contact_friction_angle must lie in [0, 90) deg");
    double rmin = 1e300;
    for (double r : p.radius) rmin = std::min(rmin, r);
    contacts = ContactParams{material, std::tan(c.contactFrictionAngle), 0.2 * rmin};
  }
  return {std::move(p), std::move(l), crit, dt, contacts};
}

long runSteps(DemSolver& solver, long steps, int samples, int frames, const LoopHooks& hooks, double initialEnergy) {
  const long sampleEvery = std::max(1L, steps / std::max(1, samples));
  const long frameEvery = frames > 0 ? std::max(1L, steps / frames) : 0;
  int frame = 0;
  for (long s = 1; s <= steps; ++s) {
    checkInterrupt();  // between steps: the state is whole when a signal ends the run
    solver.step();
    const bool sampleNow = s % sampleEvery == 0 || s == steps;
    if (sampleNow || s % 1000 == 0) {
      const Energies e = solver.energies();
      const double inside = e.kinetic + e.elastic;
      if (!std::isfinite(inside) || inside > 2.0 * (std::abs(e.work) + initialEnergy) + 1e-9) {
        const int i = worstParticle(solver.particles());
        throw std::runtime_error("the run went unstable at step " + std::to_string(s) + " (t = " +
                                 std::to_string(solver.time()) + " s) near DE " + std::to_string(i) + ": energy " +
                                 std::to_string(inside) + " J against work " + std::to_string(e.work) +
                                 " J; reduce dem.time_step or dem.time_step_safety");
      }
      if (sampleNow && hooks.sample) hooks.sample(solver, e);
      if (sampleNow && hooks.stop && hooks.stop()) {
        if (frameEvery && hooks.frame) hooks.frame(solver, frame++);
        return s;
      }
    }
    if (frameEvery && (s % frameEvery == 0 || s == steps) && hooks.frame) hooks.frame(solver, frame++);
    if (hooks.progress && (s % 256 == 0 || s == steps)) hooks.progress(s, steps);
  }
  return steps;
}

}  // namespace demix
