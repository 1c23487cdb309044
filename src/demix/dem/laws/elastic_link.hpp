#pragma once
// The linear elastic cohesive link of the seed paper, Eq. (1): stiffnesses
// from macroscopic E, nu and the packing parameters alpha, beta, gamma, and
// the incremental, objective force update. Pure functions, inlined in the
// link loop (no virtual call per link).
#include <cmath>

#include "demix/core/vec3.hpp"

namespace demix {

/// Parameters of Eq. (1).
struct MicroMacroParams {
  double youngModulus = 0;  ///< E [Pa]
  double poissonRatio = 0;  ///< nu [-]
  double alpha = 0;         ///< packing parameter [-]
  double beta = 0;          ///< packing parameter [-]
  double gamma = 0;         ///< packing parameter [-]
};

struct LinkStiffness {
  double normal;  ///< K_N [N/m]
  double shear;   ///< K_S [N/m]
};

/// Throws InputError (naming material.*) when E <= 0, nu outside (-1, 0.5),
/// or alpha, beta, gamma give a negative or infinite stiffness.
void validate(const MicroMacroParams& p);

/// Eq. (1): K_N = E S_int / D (1 + alpha) / (beta (1 + nu) + gamma (1 - alpha nu)),
/// K_S = K_N (1 - alpha nu) / (1 + nu), S_int = min(pi R_I^2, pi R_J^2).
LinkStiffness linkStiffness(const MicroMacroParams& p, double ri, double rj, double distance);

/// State and constants of one link, as the law sees them.
struct LinkState {
  double kn, ks;         ///< stiffnesses [N/m]
  double restLength;     ///< D_init [m]
  Vec3 shearForce;       ///< tangential force on I [N]
};

/// Result of one update: force on I (on J: minus it) and the torques.
/// With the lever arms a_I = shareI D and a_J = D - a_I, the torques are
/// a_I n x F_s on I and a_J n x F_s on J: shareI `couple` and
/// (1 - shareI) `couple`; together they balance the moment of the forces.
struct LinkForces {
  double normalForce;  ///< F_n, positive in tension [N]
  Vec3 forceOnI;       ///< F_n n + F_s [N]
  Vec3 couple;         ///< D n x F_s [N m]
};

/// Where the pair stands after a step.
struct LinkGeometry {
  double length;  ///< D [m]
  Vec3 normal;    ///< n, I towards J
};

/// D = |x_J - x_I| and n = (x_J - x_I) / D.
[[gnu::always_inline]] inline LinkGeometry linkGeometry(const Vec3& xi, const Vec3& xj) {
  const Vec3 d = xj - xi;
  const double len = d.norm();
  return {len, d / len};
}

/// Advance the link's shear force over dt, given the pair's geometry at t
/// (linkGeometry) and velocities at t - dt/2.
/// `shareI` = R_I / (R_I + R_J) cuts the current length D into lever arms,
/// so that a rigid rotation gives no tangential relative velocity at the cut.
/// The stored shear force follows the pair's rotation: projected on the new
/// tangent plane with its magnitude kept (the change of normal, to first
/// order), then turned by the mean spin about the normal. A rigid motion of
/// the pair thus creates no force and carries an existing one along.
/// Always inlined: called once per link and contact, its call and the
/// geometry returned through memory cost more than its body.
[[gnu::always_inline]] inline void updateShear(LinkState& s, double shareI, const LinkGeometry& g, const Vec3& vi,
                                               const Vec3& vj, const Vec3& wi, const Vec3& wj, double dt) {
  const double len = g.length;
  const Vec3& n = g.normal;
  Vec3 fs = s.shearForce;
  const double before = fs.squaredNorm();
  fs -= fs.dot(n) * n;
  const double after = fs.squaredNorm();
  if (after > 0) fs *= std::sqrt(before / after);
  fs += (0.5 * dt * (wi + wj).dot(n)) * n.cross(fs);
  const double ai = shareI * len, aj = len - ai;
  const Vec3 vrel = (vj - aj * wj.cross(n)) - (vi + ai * wi.cross(n));
  const Vec3 vt = vrel - vrel.dot(n) * n;
  fs += (s.ks * dt) * vt;
  s.shearForce = fs;
}

/// The same from the positions at t; returns the geometry.
[[gnu::always_inline]] inline LinkGeometry updateShear(LinkState& s, double shareI, const Vec3& xi, const Vec3& xj,
                                                       const Vec3& vi, const Vec3& vj, const Vec3& wi, const Vec3& wj,
                                                       double dt) {
  const LinkGeometry g = linkGeometry(xi, xj);
  updateShear(s, shareI, g, vi, vj, wi, wj, dt);
  return g;
}

/// Forces of a link given its normal force and current shear force.
inline LinkForces linkForces(const LinkGeometry& g, double normalForce, const Vec3& shearForce) {
  return {normalForce, normalForce * g.normal + shearForce, g.length * g.normal.cross(shearForce)};
}

/// The linear elastic link: F_n = K_N (D - D_init), F_s incremental.
inline LinkForces updateElasticLink(LinkState& s, double shareI, const Vec3& xi, const Vec3& xj, const Vec3& vi,
                                    const Vec3& vj, const Vec3& wi, const Vec3& wj, double dt) {
  const LinkGeometry g = updateShear(s, shareI, xi, xj, vi, vj, wi, wj, dt);
  return linkForces(g, s.kn * (g.length - s.restLength), s.shearForce);
}

/// Elastic energy stored in a link [J].
inline double linkEnergy(const LinkState& s, double normalForce) {
  return 0.5 * normalForce * normalForce / s.kn + (s.ks > 0 ? 0.5 * s.shearForce.squaredNorm() / s.ks : 0.0);
}

}  // namespace demix
