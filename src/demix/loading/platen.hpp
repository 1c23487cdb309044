#pragma once
// A rigid loading platen: a plane moving with an imposed velocity, in
// unilateral frictional contact with the DEs (the plates of a compression
// test, the bearing strips of the Brazilian test until FE strips exist).
#include <string>
#include <vector>

#include "demix/core/vec3.hpp"
#include "demix/dem/laws/elastic_link.hpp"

namespace demix {

struct Platen {
  std::string name;
  Vec3 point{Vec3::Zero()};      ///< a point of the plane at t = 0 [m]
  Vec3 normal{Vec3::UnitZ()};    ///< unit normal towards the sample
  Vec3 velocity{Vec3::Zero()};   ///< reached at the end of the ramp [m/s]
  double ramp = 0;               ///< smooth ramp from rest [s]
  bool touch = true;             ///< at the start, slide the plane along its normal onto the outermost DE
  double tanFriction = 0;        ///< tan(Phi_c) [-]
  double shearStiffnessRatio = 0;  ///< K_S / K_N, set by the solver [-]
  // Filled by the solver:
  Vec3 reaction{Vec3::Zero()};   ///< force of the platen on the sample [N]
  double peakNormalForce = 0;    ///< largest |reaction . normal| so far [N]
  std::vector<double> stiffness; ///< per DE: K_N of Eq. (1) with D = R [N/m]
  std::vector<Vec3> shear;       ///< per DE: tangential force history [N]
  std::vector<Vec3> force;       ///< per DE: force of the platen at this step [N]
  std::vector<double> frictionWork;  ///< per DE: dissipated sliding on the platen since t = 0 [J]

  /// Plane offset along its path: velocity x (ramp integral, as zones).
  double travel(double t) const;
  Vec3 pointAt(double t) const { return point + velocity * travel(t); }
};

/// Force of a platen on one DE (overlap = R - (x - p) . n > 0): normal
/// K overlap along n, incremental tangential force capped by Coulomb.
/// `shear` is the DE's history with this platen. What sliding dissipates is
/// added to `slid`, as for DE-DE contacts (dem/contacts.hpp): the work past
/// the cap, and the shear spring's energy when the DE lets go.
inline Vec3 platenForce(double k, double ks, double tanFriction, const Vec3& p, const Vec3& n, const Vec3& wallVelocity,
                        const Vec3& x, double r, const Vec3& v, const Vec3& w, double dt, Vec3& shear, double& slid) {
  const double overlap = r - (x - p).dot(n);
  if (overlap <= 0) {
    if (ks > 0) slid += 0.5 * shear.squaredNorm() / ks;
    shear.setZero();
    return Vec3::Zero();
  }
  const double fn = k * overlap;
  const Vec3 vrel = wallVelocity - (v + w.cross(-r * n));  // wall relative to the DE's contact point
  const Vec3 vt = vrel - vrel.dot(n) * n;
  shear -= shear.dot(n) * n;
  const double before = shear.norm();
  shear += ks * dt * vt;
  const double limit = tanFriction * fn, s = shear.norm();
  if (s > limit) {  // sliding by (s - limit) / ks
    if (ks > 0) slid += 0.5 * (before + limit) * (s - limit) / ks;
    shear *= limit / s;
  }
  return fn * n + shear;
}

/// What a platen's springs hold on one DE: the normal spring's and the shear spring's energy [J].
inline double platenEnergy(double k, double ks, const Vec3& n, const Vec3& force) {
  const double fn = force.dot(n);
  const Vec3 fs = force - fn * n;
  return (k > 0 ? 0.5 * fn * fn / k : 0.0) + (ks > 0 ? 0.5 * fs.squaredNorm() / ks : 0.0);
}

}  // namespace demix
