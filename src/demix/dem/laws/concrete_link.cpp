#include "demix/dem/laws/concrete_link.hpp"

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

}  // namespace demix
