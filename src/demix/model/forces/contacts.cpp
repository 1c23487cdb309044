// Frictional contacts between DEs that touch without an intact link
// (dem/contacts.hpp): the Verlet list is refreshed, then every pair's force.
#include "demix/dem/pair_stiffness.hpp"
#include "demix/model/deterministic_sum.hpp"
#include "demix/model/forces/contributors.hpp"
#include "demix/model/spectral_step.hpp"

namespace demix::forces {

namespace {

void compute(Stores& s) {
  Contacts& c = *s.contacts;
  const CohesiveLinks& l = s.links;
  const Particles& p = s.particles;
  if (s.owned.empty()) updateContactList(c, p, l);  // spread over processes, the Model's step has (parallel/)
  const auto n = std::ptrdiff_t(c.size());
  const Vec3* x = p.position.data();
  const Vec3* v = p.velocity.data();
  const Vec3* w = p.angularVelocity.data();
  const double* m = p.mass.data();
  const double dt = s.clock.timeStep, tanPhi = c.params.tanFriction, zeta = c.params.dampingRatio;
  const bool rolling = !c.rolling.empty(), damped = !c.rollingSpring.empty();
  std::uint8_t* live = c.live.data();
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t k = 0; k < n; ++k) {
    // The link still holds the pair, or, broken, still bears from D_init:
    // the force stays the zero of the list's build (Contacts::live).
    if (!live[k]) {
      if (!pairActsAsContact(l, c.link[k])) continue;
      live[k] = 1;
    }
    const int i = c.pairs[k][0], j = c.pairs[k][1];
    c.forces[k] = contactForce(c.state[k], c.shareI[k], tanPhi, x[i], x[j], v[i], v[j], w[i], w[j], dt, c.frictionWork[k],
                               zeta, zeta > 0 ? reducedMass(m[i], m[j]) : 0.0);
    // A pair apart with no moment left has nothing to update (most candidates).
    if (rolling && (c.forces[k].normalForce < 0 || c.rolling[k] != Vec3::Zero() ||
                    (damped && c.rollingSpring[k] != Vec3::Zero()))) {
      advanceRolling(c.rolling[k], damped ? &c.rollingSpring[k] : nullptr, c.params.rolling,
                     c.rollingStiffness(std::size_t(k), p), m[i], p.inertia[i], p.radius[i], m[j], p.inertia[j],
                     p.radius[j], -c.forces[k].normalForce, (x[j] - x[i]).normalized(), w[i], w[j], dt,
                     c.frictionWork[k]);
    }
  }
}

void archive(Stores& s, StateArchive& a) {
  Contacts& c = *s.contacts;
  a.array("pairs", c.pairs);
  a.array("link", c.link);
  a.array("state", c.state);
  a.array("share_i", c.shareI);
  a.array("forces", c.forces);
  a.array("rolling", c.rolling);
  if (a.loading() && c.rolling.size() != (c.params.rolling.enabled() ? c.pairs.size() : 0))
    a.fail("rolling", "the saved rolling resistance differs from the scenario's (material.rolling_*)");
  a.array("rolling_spring", c.rollingSpring);
  if (a.loading() && c.rollingSpring.size() != (c.rollingDamped() ? c.pairs.size() : 0))
    a.fail("rolling_spring", "the saved rolling dashpot differs from the scenario's (material.rolling_damping)");
  a.array("friction_work", c.frictionWork);
  a.value("friction_work_before", c.frictionWorkBefore);
  a.array("adjacency_start", c.adjacencyStart);
  a.array("adjacency", c.adjacency);
  if (a.loading()) c.live.assign(c.pairs.size(), 0);  // not saved: the force loop sets it again
  a.array("position_at_build", c.positionAtBuild);
  a.value("builds", c.builds);
}

// The pairs of earlier lists once (Contacts::frictionWorkBefore is the
// same on every process), and each pair where its first DE counts.
ExactSum friction(const Stores& s) {
  const Contacts& c = *s.contacts;
  ExactSum e = exactSum(c.size(), [&](std::size_t k) { return counts(s, c.pairs[k][0]) ? c.frictionWork[k] : 0.0; });
  if (s.countsShared) e.add(c.frictionWorkBefore);
  return e;
}

const Dissipation kDissipates[] = {{Loss::Friction, friction}};

// The pairs touching now, with their rolling springs.
void stiffness(const Stores& s, const DeMotion& u, DeMotion& ku) {
  const Contacts& c = *s.contacts;
  const Particles& p = s.particles;
  for (std::size_t k = 0; k < c.size(); ++k) {
    if (!pairActsAsContact(s.links, c.link[k])) continue;
    const auto [i, j] = c.pairs[k];
    const LinkState& st = c.state[k];
    const LinkGeometry g = linkGeometry(p.position[i], p.position[j]);
    if (g.length >= st.restLength) continue;  // apart
    const double ai = c.shareI[k] * g.length;
    addPairStiffness(st.kn, st.ks, c.rollingStiffness(k, p), g.normal, ai, g.length - ai, u.move[i], u.turn[i],
                     u.move[j], u.turn[j], ku.move[i], ku.turn[i], ku.move[j], ku.turn[j]);
  }
}

}  // namespace

const ForceContributor kContacts{
    "contacts",
    [](const Stores& s) { return s.contacts.has_value(); },
    compute,
    [](const Stores& s, std::size_t b, std::size_t e, Vec3* F, Vec3* T) {
      const Contacts& c = *s.contacts;
      addPairForces(b, e, c.adjacencyStart.data(), c.adjacency.data(), c.forces.data(), c.shareI.data(),
                    c.rolling.empty() ? nullptr : c.rolling.data(), F, T, c.live.data());
    },
    [](const Stores& s) {
      const Contacts& c = *s.contacts;
      return exactSum(c.size(), [&](std::size_t k) {
        if (!counts(s, c.pairs[k][0])) return 0.0;
        const double rolling =
            c.rolling.empty() ? 0.0 : rollingEnergy(c.rollingSpringMoment(k), c.rollingStiffness(k, s.particles));
        return linkEnergy(c.state[k], c.forces[k].normalForce) + rolling;
      });
    },
    nullptr,  // no bound of its own: the links' Gershgorin bound stands for the rubble's contacts
    archive,
    kDissipates,
    {},
    nullptr,
    nullptr,
    nullptr,
    stiffness,
};

}  // namespace demix::forces
