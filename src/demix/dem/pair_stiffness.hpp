#pragma once
// The elastic stiffness of a pair's springs, as a product K u for a small
// motion u of its two DEs: the Hessian of the springs' energy, and so the
// tangent of the force law of Eq. (1) (elastic_link.hpp), without the
// geometric terms of the forces already carried. The spectral time step
// (model/spectral_step.hpp) reads it. Pure functions.
#include "demix/core/vec3.hpp"

namespace demix {

/// What a pair's springs add to K u: normal K_N along n, shear K_S on the
/// tangential motion of the cut between the lever arms a_I and a_J (so the
/// torques are a_I n x F_s and a_J n x F_s, as the law's), and, when k_r >
/// 0, a rolling spring on the tangential part of the relative rotation.
/// (u, theta) is each DE's motion, `ku` and `kt` the force and torque rows.
inline void addPairStiffness(double kn, double ks, double kr, const Vec3& n, double ai, double aj, const Vec3& ui,
                             const Vec3& ti, const Vec3& uj, const Vec3& tj, Vec3& kui, Vec3& kti, Vec3& kuj,
                             Vec3& ktj) {
  const Vec3 d = (uj - aj * tj.cross(n)) - (ui + ai * ti.cross(n));
  const Vec3 fs = ks * (d - d.dot(n) * n);
  const Vec3 f = (kn * (uj - ui).dot(n)) * n + fs;
  kui -= f;
  kuj += f;
  kti -= ai * n.cross(fs);
  ktj -= aj * n.cross(fs);
  if (kr > 0) {
    const Vec3 spin = tj - ti;
    const Vec3 roll = kr * (spin - spin.dot(n) * n);
    kti -= roll;
    ktj += roll;
  }
}

/// The same for a DE against a fixed plane of normal n (towards the DE),
/// touching it at r along -n: a platen's springs.
inline void addPlaneStiffness(double kn, double ks, const Vec3& n, double r, const Vec3& u, const Vec3& t, Vec3& ku,
                              Vec3& kt) {
  const Vec3 c = u + r * n.cross(t);  // the motion of the touching point
  const Vec3 fs = ks * (c - c.dot(n) * n);
  ku += (kn * u.dot(n)) * n + fs;
  kt -= r * n.cross(fs);
}

}  // namespace demix
