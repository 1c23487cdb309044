#include "demix/dem/laws/elastic_link.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "demix/core/error.hpp"

namespace demix {

namespace {
std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}
}  // namespace

void validate(const MicroMacroParams& p) {
  if (!(p.youngModulus > 0)) throw InputError("material.young_modulus must be positive, got " + num(p.youngModulus));
  if (!(p.poissonRatio > -1 && p.poissonRatio < 0.5))
    throw InputError("material.poisson_ratio must lie in (-1, 0.5), got " + num(p.poissonRatio));
  const double nu = p.poissonRatio;
  const double denom = p.beta * (1 + nu) + p.gamma * (1 - p.alpha * nu);
  if (!(1 + p.alpha > 0) || !(denom > 0))
    throw InputError("material.alpha, beta, gamma give a non-positive normal stiffness (1 + alpha = " +
                     num(1 + p.alpha) + ", beta (1 + nu) + gamma (1 - alpha nu) = " + num(denom) + ")");
  if (1 - p.alpha * nu < 0)
    throw InputError("material.alpha gives a negative shear stiffness (1 - alpha nu = " + num(1 - p.alpha * nu) +
                     " < 0)");
}

LinkStiffness linkStiffness(const MicroMacroParams& p, double ri, double rj, double distance) {
  const double r = std::min(ri, rj);
  const double area = std::numbers::pi * r * r;
  const double nu = p.poissonRatio;
  const double kn = p.youngModulus * area / distance * (1 + p.alpha) /
                    (p.beta * (1 + nu) + p.gamma * (1 - p.alpha * nu));
  return {kn, kn * (1 - p.alpha * nu) / (1 + nu)};
}

}  // namespace demix
