// Rigid platens (loading/platen.hpp): forces per DE (parallel, each DE its
// own entry); reactions summed in DE order.
#include <cmath>

#include "demix/dem/pair_stiffness.hpp"
#include "demix/model/deterministic_sum.hpp"
#include "demix/model/forces/contributors.hpp"
#include "demix/model/spectral_step.hpp"
#include "demix/parallel/communicator.hpp"

namespace demix::forces {

namespace {

void compute(Stores& s) {
  const Particles& p = s.particles;
  const auto n = std::ptrdiff_t(p.size());
  const double t = s.clock.time, dt = s.clock.timeStep;
  for (Platen& w : s.platens) {
    const Vec3 at = w.pointAt(t);
    const Vec3 vw = w.velocity * ((w.travel(t + dt) - w.travel(t)) / dt);
#pragma omp parallel for schedule(static)
    for (std::ptrdiff_t i = 0; i < n; ++i) {
      if (!counts(s, std::size_t(i))) continue;  // spread over processes: an owned DE's
      const double k = w.stiffness[i];
      w.force[i] = platenForce(k, k * w.shearStiffnessRatio, w.tanFriction, at, w.normal, vw, p.position[i], p.radius[i],
                               p.velocity[i], p.angularVelocity[i], dt, w.shear[i], w.frictionWork[i]);
    }
    // The reaction, exact over the DEs (and over the processes).
    ExactSum r[3];
    for (std::ptrdiff_t i = 0; i < n; ++i)
      if (counts(s, std::size_t(i)))
        for (int a = 0; a < 3; ++a) r[a].add(w.force[i][a]);
    if (s.comm) s.comm->sum(r, 3);
    w.reaction = Vec3(r[0].value(), r[1].value(), r[2].value());
    s.work += w.reaction.dot(vw) * dt;
    w.peakNormalForce = std::max(w.peakNormalForce, std::abs(w.reaction.dot(w.normal)));
  }
}

void gather(const Stores& s, std::size_t b, std::size_t e, Vec3* F, Vec3* T) {
  const Particles& p = s.particles;
  for (const Platen& w : s.platens)
    for (std::size_t i = b; i < e; ++i) {
      F[i] += w.force[i];
      T[i] += (-p.radius[i] * w.normal).cross(w.force[i]);
    }
}

void archive(Stores& s, StateArchive& a) {
  a.expectSize("count", s.platens.size());
  for (std::size_t k = 0; k < s.platens.size(); ++k) {
    ArchiveGroup g(a, std::to_string(k));
    Platen& w = s.platens[k];
    a.value("point", w.point);
    a.value("reaction", w.reaction);
    a.value("peak_normal_force", w.peakNormalForce);
    a.array("stiffness", w.stiffness);
    a.array("shear", w.shear);
    a.array("force", w.force);
    a.array("friction_work", w.frictionWork);
  }
}

// The springs of every platen, DE by DE in a fixed order.
ExactSum energy(const Stores& s) {
  ExactSum e;
  for (const Platen& w : s.platens)
    e += exactSum(w.force.size(), [&](std::size_t i) {
      return counts(s, i) ? platenEnergy(w.stiffness[i], w.stiffness[i] * w.shearStiffnessRatio, w.normal, w.force[i])
                          : 0.0;
    });
  return e;
}

// Sliding on the platens: a term of its own, "platens_energy".
ExactSum slid(const Stores& s) {
  ExactSum e;
  for (const Platen& w : s.platens)
    e += exactSum(w.frictionWork.size(), [&](std::size_t i) { return counts(s, i) ? w.frictionWork[i] : 0.0; });
  return e;
}
const Dissipation kDissipates[] = {{Loss::Own, slid}};

// The DEs within their radius of a platen: those it presses now, and the
// layer it is about to press (at the start, the outermost DE only touches).
void stiffness(const Stores& s, const DeMotion& u, DeMotion& ku) {
  const Particles& p = s.particles;
  for (const Platen& w : s.platens) {
    const Vec3 at = w.pointAt(s.clock.time);
    for (std::size_t i = 0; i < p.size(); ++i)
      if ((p.position[i] - at).dot(w.normal) < 2 * p.radius[i])
        addPlaneStiffness(w.stiffness[i], w.stiffness[i] * w.shearStiffnessRatio, w.normal, p.radius[i], u.move[i],
                          u.turn[i], ku.move[i], ku.turn[i]);
  }
}

}  // namespace

const ForceContributor kPlatens{
    "platens",
    [](const Stores& s) { return !s.platens.empty(); },
    compute,
    gather,
    energy,
    nullptr,  // as stiff as a link of the DE's own radius: the links' Gershgorin bound stands for it
    archive,
    kDissipates,
    {},
    nullptr,
    nullptr,
    nullptr,
    stiffness,
};

}  // namespace demix::forces
