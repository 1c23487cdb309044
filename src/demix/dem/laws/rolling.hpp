#pragma once
// Rolling resistance of DEs that touch without an intact link (a moment
// transfer law, as Iwashita & Oda 1998 and, for this family of concrete
// models, Omar & Daudeville 2025): spheres alone roll over each other far
// more freely than the angular grains of crushed concrete, so the rubble
// of a DE model flows where real rubble locks. A spring on the pair's
// relative rolling, k_r = beta_r K_S Rbar^2, capped by
// |M| <= eta_r Rbar |F_n|, with Rbar = 2 R_I R_J / (R_I + R_J). The
// twist about the normal is left free. Off unless both are given (and
// eta_r > 0); intact links never carry it (their stiffness is what the
// calibration fits). Pure functions.
#include <cmath>

#include "demix/core/vec3.hpp"

namespace demix {

struct RollingParams {
  double stiffness = 0;  ///< beta_r [-]
  double friction = 0;   ///< eta_r [-]
  /// eta_r = 0 caps the moment at zero: the same as no rolling resistance.
  bool enabled() const { return stiffness > 0 && friction > 0; }
};

/// Throws InputError naming material.rolling_* for a negative or
/// non-finite value, or a friction given without a stiffness.
void validate(const RollingParams& p);

/// Rbar: the radius both the spring and the cap scale with [m].
inline double rollingRadius(double ri, double rj) { return 2 * ri * rj / (ri + rj); }

/// k_r [N m / rad] of a pair whose shear stiffness is ks.
inline double rollingStiffness(const RollingParams& p, double ks, double ri, double rj) {
  const double r = rollingRadius(ri, rj);
  return p.stiffness * ks * r * r;
}

/// Advance the rolling moment M on I (-M on J) over dt for a pair pressed
/// with |F_n| = `compression` along n (I towards J), with angular
/// velocities at t - dt/2. M follows the pair as the shear force does
/// (projected on the new tangent plane, its magnitude kept, turned by the
/// mean spin about the normal), grows by
/// k_r times the relative rolling, and is capped at eta_r Rbar |F_n|. What
/// it loses to the cap is added to `slid`, counted as for sliding: the
/// step's work less the change of what the spring holds, (|M_before| +
/// limit) (|M_trial| - limit) / (2 k_r). Apart (compression 0), M is
/// forgotten and what it held is added to `slid`.
inline void updateRolling(Vec3& moment, double kr, double rbar, double eta, double compression, const Vec3& n,
                          const Vec3& wi, const Vec3& wj, double dt, double& slid) {
  if (!(compression > 0) || !(kr > 0)) {
    if (kr > 0) slid += 0.5 * moment.squaredNorm() / kr;
    moment.setZero();
    return;
  }
  const double before = moment.norm();
  Vec3 m = moment - moment.dot(n) * n;
  m += (0.5 * dt * (wi + wj).dot(n)) * n.cross(m);
  const double after = m.norm();
  if (after > 0) m *= before / after;  // turned, not stretched
  const Vec3 spin = wj - wi;
  m += (kr * dt) * (spin - spin.dot(n) * n);
  const double limit = eta * rbar * compression, trial = m.norm();
  if (trial > limit) {
    slid += 0.5 * (before + limit) * (trial - limit) / kr;
    m *= limit / trial;  // trial > limit >= 0
  }
  moment = m;
}

/// What a rolling spring holds [J].
inline double rollingEnergy(const Vec3& moment, double kr) { return kr > 0 ? 0.5 * moment.squaredNorm() / kr : 0.0; }

}  // namespace demix
