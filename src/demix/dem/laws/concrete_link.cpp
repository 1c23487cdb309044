#include "demix/dem/laws/concrete_link.hpp"
#include "demix/dem/laws/rolling.hpp"
#include "demix/dem/laws/strain_rate.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "demix/core/error.hpp"

namespace demix {

void validate(const ConcreteParams& p) {
  auto num = [](double v) { return std::to_string(v); };
  if (!(p.tensileStrength >= 0)) throw InputError("material.tensile_strength must not be negative, got " + num(p.tensileStrength));
  if (!(p.cohesion >= 0)) throw InputError("material.cohesion must not be negative, got " + num(p.cohesion));
  if (!(p.frictionAngle >= 0 && p.frictionAngle < 0.5 * std::numbers::pi))
    throw InputError("material.friction_angle must lie in [0, 90) deg, got " + num(p.frictionAngle * 180 / std::numbers::pi));
  if (!(p.softening > 0)) throw InputError("material.softening must be positive, got " + num(p.softening));
}

void validate(const StrainRateLaw& law) {
  if (!law.enabled) return;
  if (!(law.threshold > 0)) throw InputError("material.strain_rate_threshold must be positive");
  if (!(law.breakRate > law.threshold))
    throw InputError("material.strain_rate_break must be larger than material.strain_rate_threshold");
  auto slope = [](double s) { return s >= 0 && std::isfinite(s); };
  if (!(slope(law.slopeLow) && slope(law.slopeHigh)))
    throw InputError("material.strain_rate_slopes must be finite and not negative");
  if (law.cohesionOwn && !(law.cohesionBreakRate > law.threshold))
    throw InputError("material.cohesion_strain_rate_break must be larger than material.strain_rate_threshold");
  if (law.cohesionOwn && !(slope(law.cohesionSlopeLow) && slope(law.cohesionSlopeHigh)))
    throw InputError("material.cohesion_strain_rate_slopes must be finite and not negative");
  if (!(law.filter > 0 && law.filter <= 1)) throw InputError("material.strain_rate_filter must lie in (0, 1]");
}

void validate(const RollingParams& p) {
  auto bad = [](double v) { return !(v >= 0 && std::isfinite(v)); };
  if (bad(p.stiffness)) throw InputError("material.rolling_stiffness must be finite and not negative");
  if (bad(p.friction)) throw InputError("material.rolling_friction must be finite and not negative");
  if (p.friction > 0 && !(p.stiffness > 0))
    throw InputError("material.rolling_friction needs a positive material.rolling_stiffness");
  if (!(p.damping >= 0 && p.damping < 1)) throw InputError("material.rolling_damping must lie in [0, 1)");
  if (p.damping > 0 && !p.enabled())
    throw InputError(
        "material.rolling_damping needs rolling resistance: material.rolling_stiffness and rolling_friction");
}

}  // namespace demix

#include "demix/dem/contacts.hpp"
#include "demix/dem/link_laws.hpp"

namespace demix {

void updateConcreteLinks(CohesiveLinks& l, const Particles& p, double dt) {
  const auto n = std::ptrdiff_t(l.size());
  const auto* ends = l.ends.data();
  auto* state = l.state.data();
  auto* out = l.forces.data();
  const double* share = l.shareI.data();
  const Vec3* x = p.position.data();
  const Vec3* v = p.velocity.data();
  const Vec3* w = p.angularVelocity.data();
  LinkFracture& f = l.fracture;
  const double* m = p.mass.data();
  const double xi = f.softening, tanPhi = f.tanFriction, tanContact = f.tanContactFriction;
  const double zeta = f.contactDampingRatio;
  const bool rolling = !f.rollingMoment.empty(), damped = !f.rollingSpring.empty();
  const double* inertia = p.inertia.data();
  const BilinearIncrease tensileDif = tensileIncrease(f.rate), cohesionDif = cohesionIncrease(f.rate);
  // Block by block, the pairs' geometry first: its square roots and
  // divisions do not wait on one another there, and overlap, where inside
  // the law each would wait on the last (the same bits; bench_real_step).
  constexpr std::ptrdiff_t kBlock = 64;
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t b = 0; b < n; b += kBlock) {
    const std::ptrdiff_t e = std::min(n, b + kBlock);
    LinkGeometry geometry[kBlock];
    for (std::ptrdiff_t k = b; k < e; ++k)  // a broken link finds its own, as a contact
      if (!f.broken[k]) geometry[k - b] = linkGeometry(x[ends[k][0]], x[ends[k][1]]);
    for (std::ptrdiff_t k = b; k < e; ++k) {
      const int i = ends[k][0], j = ends[k][1];
      if (f.broken[k]) {
        // A broken link bears as a contact from D_init while it stays closed.
        out[k] = f.bearing[k] ? contactForce(state[k], share[k], tanContact, x[i], x[j], v[i], v[j], w[i], w[j], dt,
                                             f.frictionWork[k], zeta, zeta > 0 ? reducedMass(m[i], m[j]) : 0.0)
                              : LinkForces{0.0, Vec3::Zero(), Vec3::Zero()};
        if (out[k].normalForce == 0) f.bearing[k] = 0;
        if (rolling && (f.bearing[k] || f.rollingMoment[k] != Vec3::Zero() ||
                        (damped && f.rollingSpring[k] != Vec3::Zero()))) {
          const double ri = p.radius[i], rj = p.radius[j];
          advanceRolling(f.rollingMoment[k], damped ? &f.rollingSpring[k] : nullptr, f.rolling,
                         rollingStiffness(f.rolling, state[k].ks, ri, rj), m[i], inertia[i], ri, m[j], inertia[j], rj,
                         -out[k].normalForce, (x[j] - x[i]).normalized(), w[i], w[j], dt, f.frictionWork[k]);
        }
        continue;
      }
      const double forceBefore = out[k].normalForce;  // F_n at t - dt
      const LinkGeometry& g = geometry[k - b];
      updateShear(state[k], share[k], g, v[i], v[j], w[i], w[j], dt);
      const double stretch = g.length - state[k].restLength, shear2 = state[k].shearForce.squaredNorm();
      double dif = 1.0, difC = 1.0;  // T and C0 raised at high strain rates (off by default)
      if (f.rate.enabled) {
        const double sample = (v[j] - v[i]).dot(g.normal) / state[k].restLength;
        f.filteredRate[k] = filterRate(f.filteredRate[k], sample, f.rate.filter);
        // The factors (>= 1) only raise the strengths: a link within its
        // static limits is elastic whatever the rate, and the same bits come
        // out without them. Only the links beyond them pay their log and exp.
        const double staticLimit = f.tensileForce[k] / state[k].kn;
        if (stretch > staticLimit || f.maxStretch[k] > staticLimit ||
            shearRuptureSquared(shear2, state[k].kn * stretch, f.cohesionForce[k], tanPhi)) {
          dif = tensileDif(f.filteredRate[k]);
          difC = f.rate.cohesionOwn ? cohesionDif(f.filteredRate[k]) : dif;
        }
      }
      const double tensileForce = dif * f.tensileForce[k];
      const NormalResponse r = concreteNormalForce(state[k].kn, tensileForce, xi, stretch, f.maxStretch[k]);
      f.maxStretch[k] = r.maxStretch;
      const bool sheared = !r.ruptured && shearRuptureSquared(shear2, r.force, difC * f.cohesionForce[k], tanPhi);
      const bool broken = r.ruptured || sheared, closed = r.force < 0;
      // Broken in shear under compression, a link goes on bearing (its normal
      // force unchanged, the shear force then limited by Coulomb).
      const double forceAfter = broken && !closed ? 0.0 : r.force;
      if (r.maxStretch > 0 || broken) {
        // What the normal spring dissipated over the step: its work less the
        // change of what it holds, F s / 2 on every branch of the secant law,
        // gives (F(t - dt) s(t) - F(t) s(t - dt)) / 2, with s(t - dt) from
        // x(t - dt) = x(t) - dt v(t - dt/2). Exact for a linear softening,
        // and it also counts what a change of the strain-rate factor moves.
        const double before = ((x[j] - dt * v[j]) - (x[i] - dt * v[i])).norm() - state[k].restLength;
        f.fractureWork[k] += 0.5 * (forceBefore * stretch - forceAfter * before);
      }
      if (broken) {
        f.broken[k] = sheared ? kBrokenInShear : kBrokenInTension;  // for ever: the pair may touch again as a contact
        f.fractureWork[k] += linkEnergy(state[k], 0.0);  // the shear spring, lost with the link
        state[k].shearForce.setZero();
        f.bearing[k] = closed;
        out[k] = closed ? linkForces(g, r.force, state[k].shearForce) : LinkForces{0.0, Vec3::Zero(), Vec3::Zero()};
        continue;
      }
      out[k] = linkForces(g, r.force, state[k].shearForce);
    }
  }
}

}  // namespace demix
