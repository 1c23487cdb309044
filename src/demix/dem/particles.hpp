#pragma once
// Discrete elements: rigid spheres, as struct of arrays.
#include <vector>

#include "demix/core/vec3.hpp"
#include "demix/packing/assembly.hpp"

namespace demix {

struct Particles {
  std::vector<Vec3> position;         ///< x at time t [m]
  std::vector<Vec3> initialPosition;  ///< x at t = 0 [m]
  std::vector<Vec3> velocity;         ///< at t - dt/2 [m/s]
  std::vector<Vec3> angularVelocity;  ///< at t - dt/2 [rad/s]
  std::vector<Vec3> force;            ///< sum of link forces at t [N]
  std::vector<Vec3> torque;           ///< sum of link torques at t [N m]
  std::vector<double> radius;         ///< [m]
  std::vector<double> mass;           ///< [kg]
  std::vector<double> inertia;        ///< 2/5 m R^2 [kg m^2]
  std::vector<int> group;             ///< mesh volume tag

  std::size_t size() const { return radius.size(); }
  /// Spheres at rest, of mass massScale(a) x density x 4/3 pi R^3 and
  /// inertia 2/5 m R^2; throws InputError if density <= 0.
  static Particles fromAssembly(const Assembly& a, double density);
};

/// The factor that makes the DEs weigh what the concrete they stand for
/// weighs: the meshed volume over the spheres' volume (1 / solid fraction),
/// one factor for the whole assembly, so that mass stays proportional to
/// R^3; 1 if the volume is not known (docs/dem.md, "Mass").
double massScale(const Assembly& a);

}  // namespace demix
