#include "demix/dem/time_step.hpp"

#include <algorithm>
#include <cmath>

namespace demix {

TimeStepEstimate criticalTimeStep(const Particles& p, const CohesiveLinks& l) {
  std::vector<double> kt(p.size(), 0.0), kr(p.size(), 0.0);
  const bool rolling = l.canBreak() && l.fracture.rolling.enabled();
  for (std::size_t k = 0; k < l.size(); ++k) {
    auto [i, j] = l.ends[k];
    const LinkState& s = l.state[k];
    const double kmax = std::max(s.kn, s.ks);
    const double ai = l.shareI[k] * s.restLength, aj = s.restLength - ai;
    kt[i] += kmax;
    kt[j] += kmax;
    // A rotation of I moves its lever end by a_i theta, coupled to J's rotation.
    kr[i] += s.ks * ai * (ai + aj);
    kr[j] += s.ks * aj * (ai + aj);
    // Broken, the pair may resist rolling too: a spring between the two
    // rotations, whose row in the stiffness matrix sums to 2 k_r.
    if (rolling) {
      const double k = rollingStiffness(l.fracture.rolling, s.ks, p.radius[i], p.radius[j]);
      kr[i] += k;
      kr[j] += k;
    }
  }
  // A dashpot of ratio zeta beside a spring shortens the stable step of
  // the central difference by sqrt(1 + zeta^2) - zeta; the rolling one's is
  // applied to the whole rotational row (on the safe side).
  const double zeta = rolling ? l.fracture.rolling.damping : 0.0;
  const double damped = std::sqrt(1 + zeta * zeta) - zeta;
  TimeStepEstimate best{1e300, -1, false};
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (kt[i] > 0) {
      double dt = 2.0 / std::sqrt(2.0 * kt[i] / p.mass[i]);
      if (dt < best.critical) best = {dt, int(i), false};
    }
    if (kr[i] > 0) {
      double dt = damped * 2.0 / std::sqrt(2.0 * kr[i] / p.inertia[i]);
      if (dt < best.critical) best = {dt, int(i), true};
    }
  }
  return best;
}

}  // namespace demix
