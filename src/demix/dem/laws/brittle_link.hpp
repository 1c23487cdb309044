#pragma once
// The brittle elastic link: Eq. (1) until its normal force reaches its
// tensile strength S_int T, or its shear force its shear strength S_int C0;
// then broken for ever, with no softening and no force after. What it held
// is dissipated as it breaks. The law users pick for glass, rock or a first
// try; after breaking, the pair touches as a contact (dem/contacts).
#include "demix/dem/laws/elastic_link.hpp"

namespace demix {

/// What a step of one link gave.
struct BrittleStep {
  LinkForces forces;     ///< zero once broken
  int broke = 0;         ///< 0: holds; else the LinkBreak of this step (1 tension, 2 shear)
  double released = 0;   ///< energy it held when it broke [J]
};

/// One intact link under the brittle law. `tensileForce` = S_int T and
/// `shearForce` = S_int C0 [N]. Tension is checked first.
inline BrittleStep updateBrittleLink(LinkState& s, double shareI, double tensileForce, double shearForce,
                                     const Vec3& xi, const Vec3& xj, const Vec3& vi, const Vec3& vj, const Vec3& wi,
                                     const Vec3& wj, double dt) {
  const LinkGeometry g = updateShear(s, shareI, xi, xj, vi, vj, wi, wj, dt);
  const double fn = s.kn * (g.length - s.restLength);
  const int broke = fn >= tensileForce ? 1 : s.shearForce.squaredNorm() >= shearForce * shearForce ? 2 : 0;
  if (!broke) return {linkForces(g, fn, s.shearForce), 0, 0.0};
  const double released = linkEnergy(s, fn);
  s.shearForce = Vec3::Zero();
  return {linkForces(g, 0.0, Vec3::Zero()), broke, released};
}

}  // namespace demix
