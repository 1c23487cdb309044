#pragma once
// Unilateral frictional contacts between DEs that touch without an intact
// cohesive link: never linked, or linked and broken (seed Fig. 7). Found at
// run time from a Verlet list (pairs closer than R_I + R_J + skin), rebuilt
// when the two largest moves of DEs since the last build add up to more
// than the skin. Linked pairs stay in the list and act only once their link
// is broken.
#include <array>
#include <cstdint>
#include <vector>

#include "demix/dem/cohesive_links.hpp"
#include "demix/dem/laws/contact_damping.hpp"

namespace demix {

struct ContactParams {
  MicroMacroParams stiffness;  ///< Eq. (1) with D = R_I + R_J
  double tanFriction = 0;      ///< tan(Phi_c) [-]
  double skin = 0;             ///< Verlet margin [m]
  RollingParams rolling;       ///< off unless given (dem/laws/rolling.hpp)
  double dampingRatio = 0;     ///< zeta of the normal dashpot (dem/laws/contact_damping.hpp); 0: none
};

struct Contacts {
  ContactParams params;
  std::vector<std::array<int, 2>> pairs;  ///< candidates (I < J), sorted
  std::vector<int> link;                  ///< the link joining the pair, or -1
  /// 1 where the pair acts as a contact: no link, or its link broken and no
  /// longer bearing. Never back to 0 (a link does not heal, nor bear
  /// again), so a pair at 0 has kept the zero force of the list's build:
  /// the force loop and the gather skip it.
  std::vector<std::uint8_t> live;
  std::vector<LinkState> state;           ///< K_N, K_S, R_I + R_J, shear history
  std::vector<double> shareI;             ///< R_I / (R_I + R_J)
  std::vector<LinkForces> forces;
  std::vector<Vec3> rolling;              ///< rolling moment that acts on I per pair (empty when off) [N m]
  std::vector<Vec3> rollingSpring;        ///< with a rolling dashpot, the spring's part of it (else empty) [N m]
  std::vector<double> frictionWork;       ///< dissipated by each pair's sliding since the list was built [J]
  double frictionWorkBefore = 0;          ///< by the pairs of earlier lists [J]
  std::vector<int> adjacencyStart, adjacency;  ///< per particle, as for links
  std::vector<Vec3> positionAtBuild;
  long builds = 0;

  std::size_t size() const { return pairs.size(); }
  double frictionEnergy() const;  ///< dissipated by sliding since the start [J]
  /// Pairs touching now (force non-zero).
  std::size_t n_active() const;
  /// k_r of pair k (0 with rolling off).
  double rollingStiffness(std::size_t k, const Particles& p) const {
    return demix::rollingStiffness(params.rolling, state[k].ks, p.radius[pairs[k][0]], p.radius[pairs[k][1]]);
  }
  bool rollingDamped() const { return params.rolling.enabled() && params.rolling.damping > 0; }
  /// What pair k's rolling spring holds: its history, without the dashpot.
  const Vec3& rollingSpringMoment(std::size_t k) const { return rollingSpring.empty() ? rolling[k] : rollingSpring[k]; }
};

/// visit(v) on every array with one entry per pair: a list spread over
/// processes is cut and joined with it.
template <class Visit>
void forEachContactArray(Contacts& c, Visit&& visit) {
  visit(c.pairs), visit(c.link), visit(c.live), visit(c.state), visit(c.shareI), visit(c.forces);
  visit(c.frictionWork);
  if (c.params.rolling.enabled()) visit(c.rolling);
  if (c.rollingDamped()) visit(c.rollingSpring);
}

/// A pair acts as a contact unless its link (-1: none) holds it, or,
/// broken, still bears from D_init.
inline bool pairActsAsContact(const CohesiveLinks& links, int link) {
  return link < 0 || (links.canBreak() && links.fracture.broken[link] && !links.fracture.bearing[link]);
}

/// Rebuild the candidate list if needed; keeps the shear history of the
/// pairs that stay. Allocates when it rebuilds (not at every step).
void updateContactList(Contacts& c, const Particles& p, const CohesiveLinks& links, bool force = false);
/// The list made anew of these candidates (I < J, sorted), with the shear
/// history of the pairs that stay.
void rebuildContactList(Contacts& c, const Particles& p, const CohesiveLinks& links,
                        std::vector<std::array<int, 2>> pairs);

/// Contact force: F_n = -K_N overlap (repulsive), incremental shear capped
/// by Coulomb, |F_s| <= tan(Phi_c) |F_n|; zero and history reset when the
/// pair is apart. What the shear spring loses, to sliding or with the
/// history on parting, is added to `slid`. Sliding dissipates the step's
/// work less the change of what the spring holds, with the force taken as
/// the mean of the step's two ends (as for the links' normal springs):
/// (|F_before| + limit) (|F_trial| - limit) / (2 K_S), the limit times the
/// slip when sliding steadily, more when the limit falls.
/// With a damping ratio zeta > 0 (and the pair's reduced mass), a normal
/// dashpot acts beside the spring (dem/laws/contact_damping.hpp): it is in
/// `forceOnI`, not in `normalForce`, which stays the spring's (what the
/// energy, the Coulomb and rolling caps and "touching" read). Its work
/// over the step, F_d v_n dt >= 0, is added to `slid`.
inline LinkForces contactForce(LinkState& s, double shareI, double tanFriction, const Vec3& xi, const Vec3& xj,
                               const Vec3& vi, const Vec3& vj, const Vec3& wi, const Vec3& wj, double dt,
                               double& slid, double dampingRatio = 0, double reducedMass = 0) {
  const double d = (xj - xi).norm();
  const double overlap = s.restLength - d;
  if (overlap <= 0) {
    if (s.ks > 0) slid += 0.5 * s.shearForce.squaredNorm() / s.ks;
    s.shearForce.setZero();
    return {0.0, Vec3::Zero(), Vec3::Zero()};
  }
  const double before = s.shearForce.norm();
  const LinkGeometry g = updateShear(s, shareI, xi, xj, vi, vj, wi, wj, dt);
  const double fn = -s.kn * overlap;
  const double limit = tanFriction * (-fn);
  const double fs = s.shearForce.norm();
  if (fs > limit) {  // sliding by (fs - limit) / K_S
    if (s.ks > 0) slid += 0.5 * (before + limit) * (fs - limit) / s.ks;
    s.shearForce *= limit / fs;
  }
  LinkForces out = linkForces(g, fn, s.shearForce);
  if (dampingRatio > 0) {
    const double vn = (vj - vi).dot(g.normal);
    const double fd = dashpotForce(dampingRatio, reducedMass, s.kn, fn, vn);
    out.forceOnI += fd * g.normal;
    slid += fd * vn * dt;
  }
  return out;
}

/// m_I m_J / (m_I + m_J) [kg].
inline double reducedMass(double mi, double mj) { return mi * mj / (mi + mj); }

}  // namespace demix
