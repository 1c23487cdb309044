// Damping of the DEs' motion, for quasi-static runs, in the two usual forms
// (off unless the scenario's [damping] asks; the bundled cases do not):
//  - Cundall's non-viscous damping (YADE's NewtonIntegrator, damping = 0.4
//    for CPM runs): each component of the unbalanced force and moment is
//    reduced by lambda times its magnitude against the velocity,
//    F_d = -lambda |F| sign(v), M_d = -lambda |M| sign(w);
//  - mass-proportional viscous damping: F_d = -c m v, M_d = -c I w.
// It acts on the free components of each DE (not on what a zone imposes),
// last in the table so that F is the whole unbalanced force. It acts
// against the velocities at t - dt/2, and counts its dissipated work per DE
// with those at t that the step implies, v + F dt / (2 m): the work of the
// discrete step, so that the balance closes as the undamped one does.
#include <cmath>
#include <limits>

#include "demix/model/forces/contributors.hpp"
#include "demix/model/deterministic_sum.hpp"

namespace demix::forces {

namespace {

constexpr const char* kName = "damping";

const ScenarioKey kKeys[] = {
    {"damping.non_viscous", "[-]", 0, {0, 1, false, true},
     "Cundall's non-viscous damping lambda: each force and moment component reduced by lambda times its "
     "magnitude against the motion (YADE's 0.4 for quasi-static CPM runs); 0: none"},
    {"damping.mass_proportional", "[1/s]", 0, {0, std::numeric_limits<double>::infinity()},
     "mass-proportional viscous damping c: F = -c m v, M = -c I w (a damping ratio c / (2 omega) at omega); "
     "the time step stays below 2 / c; 0: none"},
};

struct Damping {
  double lambda = 0, c = 0;  // non-viscous, mass-proportional [1/s]
  std::vector<double> work;  // dissipated by each DE's damping since t = 0 [J]
};

const Damping* damping(const Stores& s) { return ownState<Damping>(s, kName); }

void attach(Stores& s, const ContributorKeys& keys) {
  const double lambda = keyValue(keys, kKeys[0]), c = keyValue(keys, kKeys[1]);
  if (lambda == 0 && c == 0) return;  // off: the model carries nothing of it
  Damping& d = makeOwnState<Damping>(s, kName);
  d.lambda = lambda;
  d.c = c;
  d.work.assign(s.particles.size(), 0.0);
}

// The damping force on one component: against v, of lambda |f| and c m v.
[[gnu::always_inline]] inline double damped(double f, double v, double m, const Damping& d) {
  const double nonViscous = v > 0 ? -d.lambda * std::abs(f) : v < 0 ? d.lambda * std::abs(f) : 0.0;
  return nonViscous - d.c * m * v;
}

void gather(const Stores& s, std::size_t b, std::size_t e, Vec3* F, Vec3* T) {
  Damping& d = *const_cast<Damping*>(damping(s));  // each block writes only its own DEs' work
  const Particles& p = s.particles;
  const double dt = s.clock.timeStep;
  for (std::size_t i = b; i < e; ++i) {
    const Vec3& v = p.velocity[i];
    const Vec3& w = p.angularVelocity[i];
    const int z = s.zoneOf[i];
    double lost = 0;
    for (int a = 0; a < 3; ++a) {
      if (z < 0 || (!s.zones[z].imposed[a] && !s.zones[z].driven[a])) {  // a zone's own motion is not damped
        const double f = damped(F[i][a], v[a], p.mass[i], d);
        F[i][a] += f;
        lost -= f * (v[a] + 0.5 * dt * F[i][a] / p.mass[i]);  // against the velocity at t, as the step moves it
      }
      const double m = damped(T[i][a], w[a], p.inertia[i], d);
      T[i][a] += m;
      lost -= m * (w[a] + 0.5 * dt * T[i][a] / p.inertia[i]);
    }
    d.work[i] += lost * dt;
  }
}

CriticalStep criticalStep(const Stores& s) {
  const Damping& d = *damping(s);
  if (d.c <= 0) return {};
  return {2 / d.c, "damping.mass_proportional"};  // v (1 - c dt) stays bounded
}

void archive(Stores& s, StateArchive& a) {
  Damping& d = *const_cast<Damping*>(damping(s));
  a.array("work", d.work);
}

ExactSum dissipated(const Stores& s) {
  const Damping& d = *damping(s);
  return exactSum(d.work.size(), [&](std::size_t i) { return counts(s, i) ? d.work[i] : 0.0; });
}

const Dissipation kDissipates[] = {{Loss::Own, dissipated}};

}  // namespace

const ForceContributor kDamping{
    kName,
    [](const Stores& s) { return damping(s) != nullptr; },
    [](Stores&) {},  // all in the gather: it needs the whole unbalanced force
    gather,
    nullptr,  // stores nothing
    criticalStep,
    archive,
    kDissipates,
    kKeys,
    attach,
    [](Stores& s) { return &const_cast<Damping*>(damping(s))->work; },
};

}  // namespace demix::forces
