#include "demix/fem/bar_contact.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "demix/geometry/primitives.hpp"

namespace demix {

BarContact::BarContact(const FeModel& fe, double tanFriction) : tanFriction_(tanFriction) {
  const auto& nodes = fe.nodes;
  auto nodeMass = [&](int n) { return nodes.body[n] >= 0 ? fe.bodies[nodes.body[n]].mass : nodes.mass[n]; };
  faceMass_.resize(fe.parts.size());
  box_.resize(fe.parts.size());
  std::vector<int> surfaces;
  for (std::size_t k = 0; k < fe.parts.size(); ++k) {
    const FePart& s = fe.parts[k];
    if (s.kind == FePart::Kind::Bar || s.faces.empty()) continue;
    surfaces.push_back(int(k));
    for (const auto& f : s.faces) faceMass_[k].push_back(std::min({nodeMass(f[0]), nodeMass(f[1]), nodeMass(f[2])}));
  }
  std::vector<double> share(nodes.size(), 0.0);  // each node's half of its elements' lengths
  for (std::size_t e = 0; e < fe.beams.size(); ++e)
    for (int n : fe.beams.nodes[e]) share[n] += 0.5 * fe.beams.length0[e];
  for (const FePart& bar : fe.parts) {
    if (bar.kind != FePart::Kind::Bar) continue;
    const FeMaterial& mb = fe.materials[bar.material];
    for (int n = bar.firstNode; n < bar.firstNode + bar.nodeCount; ++n)
      for (int k : surfaces) {
        const FePart& s = fe.parts[k];
        const int weld = nodes.tie[n];
        if (weld >= s.firstNode && weld < s.firstNode + s.nodeCount) continue;
        const FeMaterial& ms = fe.materials[s.material];
        const double eStar = 1 / ((1 - mb.poisson * mb.poisson) / mb.young + (1 - ms.poisson * ms.poisson) / ms.young);
        const double nu = 0.5 * (mb.poisson + ms.poisson);
        pairs_.push_back({n, k, bar.radius, eStar * share[n], 2 * (1 - nu) / (2 - nu), nodeMass(n), 0.0});
      }
  }
  for (Pair& pr : pairs_) pr.offset = std::max(0.0, deepest(fe, pr, nodes.position[pr.node]).overlap);
  const std::size_t n = pairs_.size();
  shear_.assign(n, Vec3::Zero());
  force_.assign(n, Vec3::Zero());
  normal_.assign(n, Vec3::Zero());
  overlap_.assign(n, 0.0);
  k_.assign(n, 0.0);
  slid_.assign(n, 0.0);
  face_.assign(n, -1);
  weight_.assign(n, {0, 0, 0});
}

BarContact::Touch BarContact::deepest(const FeModel& fe, const Pair& pr, const Vec3& x) const {
  const FePart& s = fe.parts[pr.part];
  const auto& xn = fe.nodes.position;
  const double r = pr.radius;
  Touch best;
  for (std::size_t f = 0; f < s.faces.size(); ++f) {
    const Vec3 a = xn[s.faces[f][0]], b = xn[s.faces[f][1]], c = xn[s.faces[f][2]];
    if (((x.array() + r) < a.array().min(b.array()).min(c.array())).any() ||
        ((x.array() - r) > a.array().max(b.array()).max(c.array())).any())
      continue;  // the face's box is out of reach: most are, and this costs less than its normal
    const Vec3 outward = (b - a).cross(c - a).normalized();
    // One-sided (a face acts on a node in front of it), and no closer than its plane.
    const double height = (x - a).dot(outward);
    if (height <= 1e-12 * r || height >= r) continue;
    const std::array<double, 3> w = closestWeightsOnTriangle(x, a, b, c);
    const Vec3 d = x - (w[0] * a + w[1] * b + w[2] * c);
    const double dist = d.norm(), overlap = r - dist;
    if (overlap > best.overlap) best = {overlap, int(f), d / dist, w};
  }
  return best;
}

void BarContact::compute(FeModel& fe, double dt) {
  auto& nodes = fe.nodes;
  for (std::size_t k = 0; k < fe.parts.size(); ++k) {
    if (faceMass_[k].empty()) continue;
    const FePart& s = fe.parts[k];
    Vec3 lo = nodes.position[s.firstNode], hi = lo;
    for (int i = s.firstNode; i < s.firstNode + s.nodeCount; ++i) {
      lo = lo.cwiseMin(nodes.position[i]);
      hi = hi.cwiseMax(nodes.position[i]);
    }
    box_[k] = {lo, hi};
  }
  const auto n = std::ptrdiff_t(pairs_.size());
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t q = 0; q < n; ++q) {
    const Pair& pr = pairs_[q];
    const Vec3 x = nodes.position[pr.node];
    const double r = pr.radius;
    const auto& box = box_[pr.part];
    Touch t;
    if (((x.array() + r) > box[0].array()).all() && ((x.array() - r) < box[1].array()).all()) t = deepest(fe, pr, x);
    const double overlap = t.overlap - pr.offset;
    if (t.face < 0 || overlap <= 0) {  // apart: the shear spring's energy is lost
      if (k_[q] > 0) slid_[q] += 0.5 * shear_[q].squaredNorm() / (pr.shearRatio * k_[q]);
      shear_[q].setZero();
      force_[q].setZero();
      overlap_[q] = 0;
      k_[q] = 0;
      face_[q] = -1;
      continue;
    }
    const auto& f = fe.parts[pr.part].faces[t.face];
    const Vec3 nrm = t.normal;
    Vec3 vFace = Vec3::Zero();
    for (int c = 0; c < 3; ++c) vFace += t.weight[c] * nodes.velocity[f[c]];
    const Vec3 vrel = vFace - (nodes.velocity[pr.node] + nodes.angularVelocity[pr.node].cross(-r * nrm));
    const Vec3 vt = vrel - vrel.dot(nrm) * nrm;
    const double k = std::min(pr.stiffness, 0.25 * std::min(pr.mass, faceMass_[pr.part][t.face]) / (dt * dt));
    const double fn = k * overlap;
    Vec3& s = shear_[q];
    const double before = s.norm();
    s -= s.dot(nrm) * nrm;
    s += pr.shearRatio * k * dt * vt;
    const double limit = tanFriction_ * fn, sn = s.norm();
    if (sn > limit) {  // as for the DE contacts (dem/contacts.hpp)
      slid_[q] += 0.5 * (before + limit) * (sn - limit) / (pr.shearRatio * k);
      s *= limit / sn;
    }
    force_[q] = fn * nrm + s;
    normal_[q] = nrm;
    overlap_[q] = overlap;
    k_[q] = k;
    face_[q] = t.face;
    weight_[q] = t.weight;
  }
  for (std::ptrdiff_t q = 0; q < n; ++q) {  // in pair order: the same sums on any thread count
    if (face_[q] < 0) continue;
    const Pair& pr = pairs_[q];
    nodes.force[pr.node] += force_[q];
    nodes.moment[pr.node] += (-pr.radius * normal_[q]).cross(force_[q]);
    const auto& f = fe.parts[pr.part].faces[face_[q]];
    for (int c = 0; c < 3; ++c) nodes.force[f[c]] -= weight_[q][c] * force_[q];
  }
}

std::size_t BarContact::active() const {
  return std::size_t(std::count_if(face_.begin(), face_.end(), [](int f) { return f >= 0; }));
}

double BarContact::energy() const {
  double e = 0;
  for (std::size_t q = 0; q < pairs_.size(); ++q)
    if (face_[q] >= 0)
      e += 0.5 * k_[q] * overlap_[q] * overlap_[q] + 0.5 * shear_[q].squaredNorm() / (pairs_[q].shearRatio * k_[q]);
  return e;
}

double BarContact::frictionEnergy() const { return std::accumulate(slid_.begin(), slid_.end(), 0.0); }

void BarContact::archive(StateArchive& a) {
  a.expectSize("pairs", pairs_.size());
  a.array("shear", shear_);
  a.array("force", force_);
  a.array("normal", normal_);
  a.array("overlap", overlap_);
  a.array("stiffness", k_);
  a.array("friction_work", slid_);
  a.array("face", face_);
  a.array("weight", weight_);
}

}  // namespace demix
