// Cohesive links: the law chosen for the links (dem/link_laws.hpp) updates
// them all in one call.
#include "demix/dem/link_laws.hpp"
#include "demix/dem/pair_stiffness.hpp"
#include "demix/dem/time_step.hpp"
#include "demix/model/deterministic_sum.hpp"
#include "demix/model/forces/contributors.hpp"
#include "demix/model/spectral_step.hpp"

namespace demix::forces {

namespace {
// One pass over each particle's list; the moments, when there are, with it.
// A masked-out pair is skipped: its force and moment are zero, and adding
// +0 changes no sum (none can be -0, as each starts at +0). The sums run in
// registers: F and T may alias the forces read, as far as the compiler
// knows, so adding into F[i] itself would store and reload it every term.
template <bool kMoments, bool kMasked>
void gatherPairs(std::size_t begin, std::size_t end, const int* start, const int* adj, const LinkForces* f,
                 const double* shareI, const Vec3* moment, const std::uint8_t* live, Vec3* F, Vec3* T) {
  for (std::size_t i = begin; i < end; ++i) {
    Vec3 force = F[i], torque = T[i];
    for (int e = start[i]; e < start[i + 1]; ++e) {
      const int k = adj[e] >> 1;
      if constexpr (kMasked)
        if (!live[k]) continue;
      if (adj[e] & 1) {
        force -= f[k].forceOnI;
        torque += (1.0 - shareI[k]) * f[k].couple;
        if constexpr (kMoments) torque -= moment[k];
      } else {
        force += f[k].forceOnI;
        torque += shareI[k] * f[k].couple;
        if constexpr (kMoments) torque += moment[k];
      }
    }
    F[i] = force, T[i] = torque;
  }
}
}  // namespace

void addPairForces(std::size_t begin, std::size_t end, const int* start, const int* adj, const LinkForces* f,
                   const double* shareI, const Vec3* moment, Vec3* F, Vec3* T, const std::uint8_t* live) {
  if (moment && live)
    gatherPairs<true, true>(begin, end, start, adj, f, shareI, moment, live, F, T);
  else if (moment)
    gatherPairs<true, false>(begin, end, start, adj, f, shareI, moment, nullptr, F, T);
  else if (live)
    gatherPairs<false, true>(begin, end, start, adj, f, shareI, nullptr, live, F, T);
  else
    gatherPairs<false, false>(begin, end, start, adj, f, shareI, nullptr, nullptr, F, T);
}

namespace {

void archiveLinks(Stores& s, StateArchive& a) {
  CohesiveLinks& l = s.links;
  a.expectSize("count", l.size());
  a.constant("ends", l.ends);
  a.constant("share_i", l.shareI);
  a.array("state", l.state);
  a.array("forces", l.forces);
  std::uint8_t law = std::uint8_t(l.law);
  a.value("law", law);
  if (a.loading() && law != std::uint8_t(l.law)) a.fail("law", "the saved link law differs from the scenario's");
  if (!l.canBreak()) return;
  LinkFracture& f = l.fracture;
  a.constant("tensile_force", f.tensileForce);
  a.constant("cohesion_force", f.cohesionForce);
  a.array("max_stretch", f.maxStretch);
  a.array("broken", f.broken);
  a.array("bearing", f.bearing);
  a.array("fracture_work", f.fractureWork);
  a.array("friction_work", f.frictionWork);
  a.array("filtered_rate", f.filteredRate);
  a.array("compacted", f.compacted);
  if (a.loading() && f.compacted.size() != (f.compaction.enabled() ? l.size() : 0))
    a.fail("compacted", "the saved compaction differs from the scenario's (material.compaction_*)");
  a.array("rolling_moment", f.rollingMoment);
  if (a.loading() && f.rollingMoment.size() != (f.rolling.enabled() ? l.size() : 0))
    a.fail("rolling_moment", "the saved rolling resistance differs from the scenario's (material.rolling_*)");
  a.array("rolling_spring", f.rollingSpring);
  if (a.loading() && f.rollingSpring.size() != (f.rolling.enabled() && f.rolling.damping > 0 ? l.size() : 0))
    a.fail("rolling_spring", "the saved rolling dashpot differs from the scenario's (material.rolling_damping)");
}

// A link counts where its first DE does (Stores::counts).
ExactSum countedLinkSum(const Stores& s, const std::vector<double>& perLink) {
  return exactSum(perLink.size(), [&](std::size_t k) { return counts(s, s.links.ends[k][0]) ? perLink[k] : 0.0; });
}

// Softening and rupture, and the broken links' bearing sliding: counted
// only by laws that break.
const Dissipation kDissipates[] = {
    {Loss::Fracture,
     [](const Stores& s) { return s.links.canBreak() ? countedLinkSum(s, s.links.fracture.fractureWork) : ExactSum(); }},
    {Loss::Friction,
     [](const Stores& s) { return s.links.canBreak() ? countedLinkSum(s, s.links.fracture.frictionWork) : ExactSum(); }},
};

// The links that hold or bear, at their elastic stiffness (a softening
// link unloads along K_N). With rolling resistance every such pair counts
// its rolling spring as if already broken, as the Gershgorin bound does:
// the rubble's contacts are, to a few, the links' pairs.
void stiffness(const Stores& s, const DeMotion& u, DeMotion& ku) {
  const CohesiveLinks& l = s.links;
  const Particles& p = s.particles;
  const bool breaks = l.canBreak();
  const bool rolling = breaks && l.fracture.rolling.enabled();
  for (std::size_t k = 0; k < l.size(); ++k) {
    if (breaks && l.fracture.broken[k] && !l.fracture.bearing[k]) continue;
    const auto [i, j] = l.ends[k];
    const LinkState& st = l.state[k];
    const LinkGeometry g = linkGeometry(p.position[i], p.position[j]);
    const double ai = l.shareI[k] * g.length;
    const double kr = rolling ? rollingStiffness(l.fracture.rolling, st.ks, p.radius[i], p.radius[j]) : 0.0;
    addPairStiffness(st.kn, st.ks, kr, g.normal, ai, g.length - ai, u.move[i], u.turn[i], u.move[j], u.turn[j],
                     ku.move[i], ku.turn[i], ku.move[j], ku.turn[j]);
  }
}

}  // namespace

const ForceContributor kCohesiveLinks{
    "cohesive_links",
    [](const Stores&) { return true; },
    [](Stores& s) { linkLaw(s.links.law).update(s.links, s.particles, s.clock.timeStep); },
    [](const Stores& s, std::size_t b, std::size_t e, Vec3* F, Vec3* T) {
      const CohesiveLinks& l = s.links;
      const auto& rolling = l.fracture.rollingMoment;
      addPairForces(b, e, l.adjacencyStart.data(), l.adjacency.data(), l.forces.data(), l.shareI.data(),
                    rolling.empty() ? nullptr : rolling.data(), F, T);
    },
    [](const Stores& s) {
      const CohesiveLinks& l = s.links;
      if (!l.canBreak())
        return exactSum(l.size(), [&](std::size_t k) {
          return counts(s, l.ends[k][0]) ? linkEnergy(l.state[k], l.forces[k].normalForce) : 0.0;
        });
      // A softened link holds what its secant gives back: F_n^2 / (2 k_secant).
      const LinkFracture& f = l.fracture;
      const BilinearIncrease tensileDif = tensileIncrease(f.rate);
      return exactSum(l.size(), [&](std::size_t k) {
        if (!counts(s, l.ends[k][0])) return 0.0;
        const LinkState& st = l.state[k];
        const double fn = l.forces[k].normalForce;
        if (f.broken[k]) {
          if (f.rollingMoment.empty()) return linkEnergy(st, fn);
          const auto [i, j] = l.ends[k];
          const double kr = rollingStiffness(f.rolling, st.ks, s.particles.radius[i], s.particles.radius[j]);
          const Vec3& spring = f.rollingSpring.empty() ? f.rollingMoment[k] : f.rollingSpring[k];  // without the dashpot
          return linkEnergy(st, fn) + (kr > 0 ? rollingEnergy(spring, kr) : 0.0);
        }
        if (fn <= 0 || f.maxStretch[k] <= 0) return linkEnergy(st, fn);
        const double dif = f.rate.enabled ? tensileDif(f.filteredRate[k]) : 1.0;
        const double ksec = secantStiffness(st.kn, dif * f.tensileForce[k], f.softening, f.maxStretch[k]);
        return linkEnergy(st, 0.0) + (ksec > 0 ? 0.5 * fn * fn / ksec : 0.0);
      });
    },
    [](const Stores& s) {
      const TimeStepEstimate t = criticalTimeStep(s.particles, s.links);
      return CriticalStep{t.critical, t.rotational ? "a DE's rotation (Gershgorin bound)" : "a DE's translation (Gershgorin bound)"};
    },
    archiveLinks,
    kDissipates,
    {},
    nullptr,
    nullptr,
    nullptr,
    stiffness,
};

}  // namespace demix::forces
