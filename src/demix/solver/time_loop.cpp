#include "demix/solver/time_loop.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "demix/core/error.hpp"
#include "demix/core/interrupt.hpp"
#include "demix/parallel/communicator.hpp"
#include "demix/parallel/decomposition.hpp"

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
  std::optional<ContactParams> contacts;
  if (c.fracture) {
    if (!(c.contactFrictionAngle >= 0 && c.contactFrictionAngle < 1.5707963267948966))
      throw InputError("material.contact_friction_angle must lie in [0, 90) deg");
    if (!(c.contactRestitution >= minContactRestitution() && c.contactRestitution <= 1))
      throw InputError("material.contact_restitution must lie in [" + std::to_string(minContactRestitution()) + ", 1]");
    const double zeta = contactDampingRatio(c.contactRestitution);
    enableFracture(l, p, *c.fracture, c.strainRate, c.contactFrictionAngle, c.rolling, zeta,
                   c.law);
    double rmin = 1e300;
    for (double r : p.radius) rmin = std::min(rmin, r);
    contacts = ContactParams{material, std::tan(c.contactFrictionAngle), 0.2 * rmin, c.rolling, zeta};
  }
  return {std::move(p), std::move(l), contacts};
}

TimeLoop::TimeLoop(Model& solver, long steps, int samples, int frames, LoopHooks hooks, double initialEnergy,
                   RunCounters* counters)
    : solver_(solver),
      total_(steps),
      sampleEvery_(std::max(1L, steps / std::max(1, samples))),
      frameEvery_(frames > 0 ? std::max(1L, steps / frames) : 0),  // with or without a hook: the same collectives
      checkpointEvery_(hooks.checkpointEvery > 0 ? hooks.checkpointEvery
                       : hooks.checkpointEveryTime > 0
                           ? std::max(1L, std::lround(hooks.checkpointEveryTime / solver.timeStep()))
                           : 0),
      hooks_(std::move(hooks)),
      initialEnergy_(initialEnergy),
      counters_(counters) {
  // Spread over processes, a process holds its DEs and their halo only.
  if (hooks_.recheckStep && !solver.decomposition()) recheckEvery_ = std::max(1000L, steps / 10);
}

void TimeLoop::recheckStep(long step) {
  const CriticalStep now = solver_.criticalStep(TimeStepBound::Spectral);
  leastCritical_ = std::min(leastCritical_, now.step);
  if (solver_.timeStep() <= now.step) return;
  char msg[400];
  std::snprintf(msg, sizeof msg,
                "at step %ld (t = %.6g s) the step of %.4g s is above the critical step of %s, now %.4g s, as links "
                "broke and contacts formed: reduce dem.time_step_safety (or dem.time_step)",
                step, solver_.time(), solver_.timeStep(), now.limitedBy.c_str(), now.step);
  throw std::runtime_error(msg);
}

// A signal, once every process has it in view: spread over processes, they
// compare at the same steps on each, so that all stop, and save, at the
// same one. They compare about every 0.1 s (at most every step, at least
// every 16 steps), well within the second that mpirun gives them before its SIGKILL:
// the slowest process's time per step sets the next interval, alike on all.
int TimeLoop::agreedInterrupt(long step) {
  const Decomposition* d = solver_.decomposition();
  if (!d) return pendingInterrupt();
  if (step < nextAgreement_) return 0;
  constexpr double kEvery = 0.1;  // [s]
  constexpr long kMostSteps = 16;
  const long since = std::max(1L, step - lastAgreement_);
  double seen[2] = {double(pendingInterrupt()), sinceAgreement_ / double(since)};
  d->comm->max(seen, 2);
  const long steps = seen[1] > 0 ? std::clamp(long(kEvery / seen[1]), 1L, kMostSteps) : kMostSteps;
  lastAgreement_ = step, nextAgreement_ = step + steps, sinceAgreement_ = 0;
  if (seen[0] != 0) stopAgreed();
  return int(seen[0]);
}

long TimeLoop::advance(long n) {
  RunCounters& c = counters();
  const LoopHooks& h = hooks_;
  const long steps = total_, first = c.step;
  const long last = std::min(steps, c.step + std::max(0L, n));
  if (stopped_) return 0;
  int& frame = c.frame;
  // Frames: the state at t = 0, every frameEvery steps, and the end, with no
  // frame closer than half an interval before the end's.
  auto writeFrame = [&] {
    solver_.synchronise(true);  // spread over processes: on every one, whichever writes
    if (h.frame) h.frame(solver_, frame);
    ++frame;
  };
  if (frameEvery_ && c.step == 0 && frame == 0) writeFrame();
  const auto frameNow = [&](long s) { return s == steps || (s % frameEvery_ == 0 && steps - s >= frameEvery_ / 2); };
  for (long s = c.step + 1; s <= last; ++s) {
    // Between steps: the state is whole when a signal ends the run.
    if (const int signal = agreedInterrupt(s)) {
      if (h.checkpoint) h.checkpoint(solver_, c);
      throw Interrupted(signal);
    }
    const auto began = std::chrono::steady_clock::now();
    solver_.step();
    const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
    threads_.stepTook(took);
    sinceAgreement_ += took;
    c.step = s;
    const bool sampleNow = s % sampleEvery_ == 0 || s == steps;
    if (sampleNow || s % 1000 == 0) {
      const Energies e = solver_.energies();
      const double inside = e.kinetic + e.elastic;
      if (!std::isfinite(inside) || inside > 2.0 * (std::abs(e.work) + initialEnergy_) + 1e-9) {
        const int i = worstParticle(solver_.particles());
        char msg[320];
        std::snprintf(msg, sizeof msg,
                      "the run went unstable at step %ld (t = %.6g s) near DE %d: energy %.4g J against work %.4g J; "
                      "reduce dem.time_step_safety, or check the imposed motions and forces",
                      s, solver_.time(), i, inside, e.work);
        throw std::runtime_error(msg);
      }
      if (sampleNow && h.sample) {
        // Spread over processes: what the sample reads, current where it reads it.
        if (h.sampleReads) solver_.synchronise(*h.sampleReads);
        else solver_.synchronise(false);
        h.sample(solver_, e);
      }
      if (sampleNow && h.stop && h.stop()) {
        if (frameEvery_) writeFrame();
        stopped_ = true;
        return s - first;
      }
    }
    if (recheckEvery_ && s % recheckEvery_ == 0 && s < steps) recheckStep(s);
    if (frameEvery_ && frameNow(s)) writeFrame();
    if (h.progress && (s % 256 == 0 || s == steps)) h.progress(s, steps, solver_.time());
    if (h.checkpoint && checkpointEvery_ > 0 && s % checkpointEvery_ == 0 && s < steps) h.checkpoint(solver_, c);
  }
  return last - first;
}

long runSteps(Model& solver, long steps, int samples, int frames, const LoopHooks& hooks, double initialEnergy,
              RunCounters* counters) {
  TimeLoop loop(solver, steps, samples, frames, hooks, initialEnergy, counters);
  loop.finish();
  return loop.step();
}

}  // namespace demix
