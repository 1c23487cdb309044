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
// calibration fits). A dashpot may act beside the spring while the moment
// is below its cap ("model C" of Ai, Chen, Rotter & Ooi 2011): M_d = c_r
// times the relative rolling speed, c_r = 2 zeta_r sqrt(I_r k_r). Without
// it the spring rocks a resting heap's grains back and forth for ever.
// Pure functions.
#include <cmath>

#include "demix/core/vec3.hpp"

namespace demix {

struct RollingParams {
  double stiffness = 0;  ///< beta_r [-]
  double friction = 0;   ///< eta_r [-]
  double damping = 0;    ///< zeta_r: the dashpot's damping ratio [-]; 0: none
  /// eta_r = 0 caps the moment at zero: the same as no rolling resistance.
  bool enabled() const { return stiffness > 0 && friction > 0; }
};

/// Throws InputError naming material.rolling_* for a negative or
/// non-finite value, a friction given without a stiffness, or a damping
/// ratio outside [0, 1) or without rolling resistance.
void validate(const RollingParams& p);

/// Rbar: the radius both the spring and the cap scale with [m].
inline double rollingRadius(double ri, double rj) { return 2 * ri * rj / (ri + rj); }

/// k_r [N m / rad] of a pair whose shear stiffness is ks.
inline double rollingStiffness(const RollingParams& p, double ks, double ri, double rj) {
  const double r = rollingRadius(ri, rj);
  return p.stiffness * ks * r * r;
}

/// I_r = (1 / (I_I + m_I R_I^2) + 1 / (I_J + m_J R_J^2))^-1: the rolling
/// inertia of the pair, each sphere turning about its contact point [kg m^2].
inline double rollingInertia(double mi, double ii, double ri, double mj, double ij, double rj) {
  return 1 / (1 / (ii + mi * ri * ri) + 1 / (ij + mj * rj * rj));
}

/// c_r = 2 zeta_r sqrt(I_r k_r) [N m s]: zeta_r of the pair's rolling mode.
inline double rollingDamping(double zeta, double inertia, double kr) { return 2 * zeta * std::sqrt(inertia * kr); }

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
/// Returns the dashpot's moment on I, c_r times the relative rolling
/// speed, while M stays below its cap (zero at the cap, apart, or with c_r
/// = 0); its work, c_r |relative rolling speed|^2 dt, is added to `slid`.
inline Vec3 updateRolling(Vec3& moment, double kr, double rbar, double eta, double compression, const Vec3& n,
                          const Vec3& wi, const Vec3& wj, double dt, double& slid, double cr = 0) {
  if (!(compression > 0) || !(kr > 0)) {
    if (kr > 0) slid += 0.5 * moment.squaredNorm() / kr;
    moment.setZero();
    return Vec3::Zero();
  }
  const double before = moment.norm();
  Vec3 m = moment - moment.dot(n) * n;
  m += (0.5 * dt * (wi + wj).dot(n)) * n.cross(m);
  const double after = m.norm();
  if (after > 0) m *= before / after;  // turned, not stretched
  const Vec3 spin = wj - wi;
  const Vec3 rolling = spin - spin.dot(n) * n;
  m += (kr * dt) * rolling;
  const double limit = eta * rbar * compression, trial = m.norm();
  moment = m;
  if (trial > limit) {
    slid += 0.5 * (before + limit) * (trial - limit) / kr;
    moment *= limit / trial;  // trial > limit >= 0
    return Vec3::Zero();
  }
  if (!(cr > 0)) return Vec3::Zero();
  slid += cr * rolling.squaredNorm() * dt;
  return cr * rolling;
}

/// One pair's step as the link and contact loops keep it: `acting` is the
/// moment the gather applies; with a dashpot (zeta_r > 0) `spring` holds the
/// spring's own moment, its history, and acting = spring + dashpot; without
/// one `spring` is null and `acting` is the spring's moment itself. The
/// pair: masses, inertias and radii of I and J.
inline void advanceRolling(Vec3& acting, Vec3* spring, const RollingParams& p, double kr, double mi, double ii,
                           double ri, double mj, double ij, double rj, double compression, const Vec3& n,
                           const Vec3& wi, const Vec3& wj, double dt, double& slid) {
  Vec3& m = spring ? *spring : acting;
  const double cr = spring ? rollingDamping(p.damping, rollingInertia(mi, ii, ri, mj, ij, rj), kr) : 0;
  const Vec3 dashpot = updateRolling(m, kr, rollingRadius(ri, rj), p.friction, compression, n, wi, wj, dt, slid, cr);
  if (spring) acting = m + dashpot;
}

/// What a rolling spring holds [J].
inline double rollingEnergy(const Vec3& moment, double kr) { return kr > 0 ? 0.5 * moment.squaredNorm() / kr : 0.0; }

}  // namespace demix
