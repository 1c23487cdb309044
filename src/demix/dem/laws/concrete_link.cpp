#include "demix/dem/laws/concrete_link.hpp"
#include "demix/dem/laws/strain_rate.hpp"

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
  if (!(law.slopeLow >= 0 && law.slopeHigh >= 0)) throw InputError("material.strain_rate_slopes must not be negative");
  if (!(law.filter > 0 && law.filter <= 1)) throw InputError("material.strain_rate_filter must lie in (0, 1]");
}

}  // namespace demix
