#pragma once
// Normal damping of the contacts between DEs that touch without an intact
// link (broken links that bear, and new contacts): a dashpot beside the
// contact's spring, c = 2 zeta sqrt(m* K_N), m* = m_I m_J / (m_I + m_J).
// Without it two fragments bounce off each other elastically for ever and
// crushed concrete becomes a granular gas, where real fragments collide
// inelastically. The user gives the restitution e of a free head-on
// collision; zeta is solved from it. The dashpot never pulls: the spring
// and the dashpot together are clipped at zero, so a free collision of the
// linear spring-dashpot rebounds with (Schwager & Poeschel 2007)
//   e = exp(-beta t_c) |cos(omega t_c) - (beta / omega) sin(omega t_c)|,
//   omega t_c = pi - atan2(2 beta omega, omega^2 - beta^2),
// beta = zeta omega_0, omega = omega_0 sqrt(1 - zeta^2), t_c the instant
// the force reaches zero. Off (e = 1) unless given. Pure functions.
#include <algorithm>
#include <cmath>
#include <numbers>

namespace demix {

/// Damping ratios beyond it are refused: e tends to about 0.136 at
/// critical damping, and the spring-dashpot clipped at zero cannot go lower.
inline constexpr double kMaxContactDampingRatio = 0.99;

/// e of a free head-on collision for damping ratio zeta in [0, 1).
inline double clippedRestitution(double zeta) {
  if (!(zeta > 0)) return 1.0;
  const double omega = std::sqrt(1 - zeta * zeta);  // omega_0 = 1: e depends on zeta alone
  const double tc = (std::numbers::pi - std::atan2(2 * zeta * omega, omega * omega - zeta * zeta)) / omega;
  return std::exp(-zeta * tc) * std::abs(std::cos(omega * tc) - (zeta / omega) * std::sin(omega * tc));
}

/// The lowest restitution a contact can be given.
inline double minContactRestitution() { return clippedRestitution(kMaxContactDampingRatio); }

/// zeta whose free collision rebounds with e in [minContactRestitution(), 1]
/// (e falls monotonically with zeta: bisection to machine precision).
inline double contactDampingRatio(double e) {
  if (e >= 1) return 0.0;
  double low = 0, high = kMaxContactDampingRatio;
  for (int k = 0; k < 60; ++k) {
    const double mid = 0.5 * (low + high);
    (clippedRestitution(mid) > e ? low : high) = mid;
  }
  return 0.5 * (low + high);
}

/// The dashpot's normal force [N] (positive pulls I towards J, as F_n) for a
/// pair whose spring pushes with `springForce` <= 0 and whose centres part at
/// `normalVelocity` [m/s]: c v_n, limited so that the sum never pulls.
inline double dashpotForce(double zeta, double reducedMass, double kn, double springForce, double normalVelocity) {
  const double c = 2 * zeta * std::sqrt(reducedMass * kn);
  return std::min(c * normalVelocity, -springForce);
}

}  // namespace demix
