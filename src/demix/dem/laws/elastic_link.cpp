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

#include "demix/dem/link_laws.hpp"

namespace demix {

void updateElasticLinks(CohesiveLinks& l, const Particles& p, double dt) {
  const auto n = std::ptrdiff_t(l.size());
  const auto* ends = l.ends.data();
  auto* state = l.state.data();
  auto* out = l.forces.data();
  const double* share = l.shareI.data();
  const Vec3* x = p.position.data();
  const Vec3* v = p.velocity.data();
  const Vec3* w = p.angularVelocity.data();
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t k = 0; k < n; ++k) {
    const int i = ends[k][0], j = ends[k][1];
    out[k] = updateElasticLink(state[k], share[k], x[i], x[j], v[i], v[j], w[i], w[j], dt);
  }
}

}  // namespace demix
