#include "demix/dem/particles.hpp"

#include <numbers>

#include "demix/core/error.hpp"

namespace demix {

double massScale(const Assembly& a) {
  if (!(a.volume > 0)) return 1;
  const double spheres = a.sphereVolume();
  return spheres > 0 ? a.volume / spheres : 1;
}

Particles Particles::fromAssembly(const Assembly& a, double density) {
  if (!(density > 0)) throw InputError("material.density must be positive, got " + std::to_string(density));
  const double scale = massScale(a);
  Particles p;
  const std::size_t n = a.size();
  p.position = a.center;
  p.initialPosition = a.center;
  p.velocity.assign(n, Vec3::Zero());
  p.angularVelocity.assign(n, Vec3::Zero());
  p.force.assign(n, Vec3::Zero());
  p.torque.assign(n, Vec3::Zero());
  p.radius = a.radius;
  p.group = a.group;
  p.mass.resize(n);
  p.inertia.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double r = a.radius[i];
    p.mass[i] = scale * density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
    p.inertia[i] = 0.4 * p.mass[i] * r * r;
  }
  return p;
}

}  // namespace demix
