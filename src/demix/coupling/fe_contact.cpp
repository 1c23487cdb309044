#include "demix/coupling/fe_contact.hpp"

#include <algorithm>
#include <cmath>

#include "demix/core/byte_pack.hpp"
#include "demix/core/error.hpp"
#include "demix/coupling/bond_links.hpp"
#include "demix/geometry/cell_grid.hpp"
#include "demix/geometry/primitives.hpp"
#include "demix/parallel/communicator.hpp"

namespace demix {

namespace {
struct Touch {
  double overlap = -1e300;
  Vec3 normal{Vec3::Zero()};  // from the FE feature to the DE centre
  std::array<double, 3> weight{0, 0, 0};
  Vec3 arm{Vec3::Zero()};
};
}  // namespace

FeContact::FeContact(const FeModel& fe, const Particles& p, FeContactParams params) : params_(std::move(params)) {
  if (params_.stiffness.size() != p.size()) throw std::logic_error("FeContact: one stiffness per DE");
  if (params_.skin <= 0) {
    double rmax = 0;
    for (double r : p.radius) rmax = std::max(rmax, r);
    params_.skin = 0.2 * rmax;
  }
  auto lightest = [&](const int* nodes, int count) {
    double m = 1e300;
    for (int c = 0; c < count; ++c) {
      const int b = fe.nodes.body[nodes[c]];
      m = std::min(m, b >= 0 ? fe.bodies[b].mass : fe.nodes.mass[nodes[c]]);
    }
    return m;
  };
  for (std::size_t k = 0; k < fe.parts.size(); ++k) {
    const FePart& part = fe.parts[k];
    if (part.kind == FePart::Kind::Bar) {
      for (int e = part.firstElement; e < part.firstElement + part.elementCount; ++e) {
        const std::array<int, 3> n{fe.beams.nodes[e][0], fe.beams.nodes[e][1], -1};
        features_.push_back({int(k), 2, n, part.radius, lightest(n.data(), 2), e});
      }
    } else {
      for (const auto& f : part.faces) features_.push_back({int(k), 3, f, 0.0, lightest(f.data(), 3), -1});
    }
  }
  findEmbedded(p, fe);
  update(p, fe, true);
}

void FeContact::findEmbedded(const Particles& p, const FeModel& fe) {
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t k = 0; k < fe.parts.size(); ++k) {
      const FePart& bar = fe.parts[k];
      if (bar.kind != FePart::Kind::Bar) continue;
      double deepest = 0;
      for (int e = bar.firstElement; e < bar.firstElement + bar.elementCount; ++e) {
        const Vec3 a = fe.nodes.position[fe.beams.nodes[e][0]], ab = fe.nodes.position[fe.beams.nodes[e][1]] - a;
        const double s = std::clamp((p.position[i] - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
        deepest = std::max(deepest, p.radius[i] + bar.radius - (p.position[i] - (a + s * ab)).norm());
      }
      if (deepest > 0) {
        embedded_.push_back({int(i), int(k)});
        embeddedOverlap_.push_back(deepest);
      }
    }
}

void FeContact::update(const Particles& p, const FeModel& fe, bool force, const std::vector<std::uint8_t>& owned,
                       const Communicator* comm) {
  if (!force) {
    double de = 0, fem = 0;
    const auto n = std::ptrdiff_t(p.size());
#pragma omp parallel for reduction(max : de) schedule(static)
    for (std::ptrdiff_t i = 0; i < n; ++i)
      if (owned.empty() || owned[i]) de = std::max(de, (p.position[i] - deAtBuild_[i]).squaredNorm());
    if (comm) comm->max(&de, 1);
    for (std::size_t i = 0; i < fe.nodes.size(); ++i)
      fem = std::max(fem, (fe.nodes.position[i] - feAtBuild_[i]).squaredNorm());
    if (std::sqrt(de) + std::sqrt(fem) < params_.skin) return;
  }
  rebuild(p, fe, owned, comm);
}

void FeContact::rebuild(const Particles& p, const FeModel& fe, const std::vector<std::uint8_t>& owned,
                        const Communicator* comm) {
  ++rebuilds_;
  deAtBuild_ = p.position;
  feAtBuild_ = fe.nodes.position;
  const double skin = params_.skin;
  std::vector<Group> groups;
  std::vector<int> candidates;
  if (!features_.empty()) {
    std::vector<Box3> boxes(features_.size());
    Box3 all;
    double extent = 0, rmax = 0;
    for (std::size_t f = 0; f < features_.size(); ++f) {
      const Feature& ft = features_[f];
      for (int c = 0; c < ft.count; ++c) boxes[f].extend(fe.nodes.position[ft.nodes[c]]);
      boxes[f].lo.array() -= ft.radius;
      boxes[f].hi.array() += ft.radius;
      all.extend(boxes[f].lo);
      all.extend(boxes[f].hi);
      extent = std::max(extent, boxes[f].size().maxCoeff());
    }
    for (double r : p.radius) rmax = std::max(rmax, r);
    CellGrid binned(all, std::max(2 * (rmax + skin), extent));
    binned.build(boxes);
    std::vector<int> found;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (!owned.empty() && !owned[i]) continue;
      const Vec3 x = p.position[i];
      const double reach = p.radius[i] + skin;
      if ((x.array() + reach < all.lo.array()).any() || (x.array() - reach > all.hi.array()).any()) continue;
      found.clear();
      binned.forEachInBox(x.array() - reach, x.array() + reach, [&](int f) {
        const Box3& b = boxes[f];
        if ((x.array() + reach < b.lo.array()).any() || (x.array() - reach > b.hi.array()).any()) return;
        found.push_back(f);
      });
      std::sort(found.begin(), found.end());  // features are numbered part by part
      found.erase(std::unique(found.begin(), found.end()), found.end());
      for (std::size_t a = 0; a < found.size();) {
        std::size_t b = a;
        while (b < found.size() && features_[found[b]].part == features_[found[a]].part) ++b;
        groups.push_back({int(i), features_[found[a]].part, int(candidates.size()), int(b - a)});
        candidates.insert(candidates.end(), found.begin() + a, found.begin() + b);
        a = b;
      }
    }
  }
  // Keep the friction history of the pairs that stay candidates (both lists are in (DE, part) order).
  std::vector<Vec3> shear(groups.size(), Vec3::Zero());
  for (std::size_t a = 0, b = 0; a < groups.size() && b < groups_.size();) {
    const auto ka = std::pair(groups[a].de, groups[a].part), kb = std::pair(groups_[b].de, groups_[b].part);
    if (ka == kb) shear[a++] = shear_[b++];
    else if (ka < kb) ++a;
    else ++b;
  }
  // What the old list slid, over every process, counted by the first.
  ExactSum before = frictionSum();
  if (comm) comm->sum(&before, 1);
  slidBefore_ = !comm || comm->rank() == 0 ? before.value() : 0.0;
  groups_ = std::move(groups);
  candidates_ = std::move(candidates);
  shear_ = std::move(shear);
  const std::size_t n = groups_.size();
  slid_.assign(n, 0.0);
  force_.assign(n, Vec3::Zero());
  torque_.assign(n, Vec3::Zero());
  overlap_.assign(n, 0.0);
  stiffness_.assign(n, 0.0);
  feature_.assign(n, -1);
  weight_.assign(n, {0, 0, 0});
  arm_.assign(n, Vec3::Zero());
  findBonds();
  groupOffset_.assign(groups_.size(), 0.0);
  for (std::size_t g = 0; g < groups_.size(); ++g) {
    const std::array<int, 2> key{groups_[g].de, groups_[g].part};
    const auto it = std::lower_bound(embedded_.begin(), embedded_.end(), key);
    if (it != embedded_.end() && *it == key) groupOffset_[g] = embeddedOverlap_[std::size_t(it - embedded_.begin())];
  }
  deStart_.assign(p.size() + 1, 0);
  indexByDe();
}

void FeContact::indexByDe() {
  std::fill(deStart_.begin(), deStart_.end(), 0);
  for (const Group& g : groups_) ++deStart_[g.de + 1];
  for (std::size_t i = 0; i + 1 < deStart_.size(); ++i) deStart_[i + 1] += deStart_[i];
}

void FeContact::computeContacts(const Particles& p, const FeModel& fe, double dt) {
  const auto n = std::ptrdiff_t(groups_.size());
  const auto& xn = fe.nodes.position;
  const auto& vn = fe.nodes.velocity;
  const auto& wn = fe.nodes.angularVelocity;
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t g = 0; g < n; ++g) {
    const Group& grp = groups_[g];
    const int i = grp.de;
    const Vec3 x = p.position[i];
    const double R = p.radius[i];
    Touch best;
    int bestFeature = -1;
    // A bonded pair's interface is its bond link while that holds: the bar
    // pushes it only where the DE enters the steel (beyond its embedding),
    // and without friction, the bond law being the whole interface shear.
    // Without that push, a DE crushing its bond spring (perfectly plastic in
    // compression) would pass through the bar.
    const bool bonded = groupBond_[g] >= 0 && !(*bondState_)[groupBond_[g]].broken;
    for (int c = grp.first; c < grp.first + grp.count; ++c) {
      const Feature& f = features_[candidates_[c]];
      if (f.element >= 0 && fe.beams.broken[f.element]) continue;  // a snapped bar leaves no cylinder behind
      Touch t;
      if (f.count == 2) {
        const Vec3 a = xn[f.nodes[0]], ab = xn[f.nodes[1]] - a;
        const double s = std::clamp((x - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
        const Vec3 d = x - (a + s * ab);
        const double dist = d.norm();
        if (dist < 1e-300) continue;
        t.normal = d / dist;
        t.overlap = R + f.radius - dist - groupOffset_[g];
        t.weight = {1 - s, s, 0};
        t.arm = f.radius * t.normal;
      } else {
        const Vec3 a = xn[f.nodes[0]], b = xn[f.nodes[1]], cc = xn[f.nodes[2]];
        t.weight = closestWeightsOnTriangle(x, a, b, cc);
        const Vec3 q = t.weight[0] * a + t.weight[1] * b + t.weight[2] * cc;
        const Vec3 outward = (b - a).cross(cc - a).normalized();
        const Vec3 d = x - q;
        const double dist = d.norm();
        // One-sided: a face acts only on spheres whose centre is in front of
        // it (the far faces of a thin part must not pull a sphere through).
        if (d.dot(outward) <= 1e-12 * R) continue;
        t.normal = d / dist;
        t.overlap = R - dist;
      }
      if (t.overlap > best.overlap) best = t, bestFeature = candidates_[c];
    }
    if (bestFeature < 0 || best.overlap <= 0) {  // apart: the shear spring's energy is lost
      if (stiffness_[g] > 0 && params_.shearRatio > 0)
        slid_[g] += 0.5 * shear_[g].squaredNorm() / (params_.shearRatio * stiffness_[g]);
      shear_[g].setZero();
      force_[g].setZero();
      torque_[g].setZero();
      overlap_[g] = 0;
      feature_[g] = -1;
      continue;
    }
    const Feature& f = features_[bestFeature];
    const Vec3 nrm = best.normal;
    Vec3 vFe = Vec3::Zero(), wFe = Vec3::Zero();
    for (int c = 0; c < f.count; ++c) {
      vFe += best.weight[c] * vn[f.nodes[c]];
      wFe += best.weight[c] * wn[f.nodes[c]];
    }
    vFe += wFe.cross(best.arm);
    const Vec3 vrel = vFe - (p.velocity[i] + p.angularVelocity[i].cross(-R * nrm));
    const Vec3 vt = vrel - vrel.dot(nrm) * nrm;
    const double k = std::min(params_.stiffness[i], 0.25 * std::min(p.mass[i], f.mass) / (dt * dt));
    const double fn = k * best.overlap;
    Vec3& s = shear_[g];
    const double before = s.norm();
    s -= s.dot(nrm) * nrm;
    s += params_.shearRatio * k * dt * vt;
    const double limit = bonded ? 0.0 : params_.tanFriction * fn, sn = s.norm();
    if (sn > limit) {
      if (params_.shearRatio > 0)  // as for the DE contacts (dem/contacts.hpp)
        slid_[g] += 0.5 * (before + limit) * (sn - limit) / (params_.shearRatio * k);
      s *= limit / sn;
    }
    force_[g] = fn * nrm + s;
    torque_[g] = (-R * nrm).cross(force_[g]);
    overlap_[g] = best.overlap;
    stiffness_[g] = k;
    feature_[g] = bestFeature;
    weight_[g] = best.weight;
    arm_[g] = best.arm;
  }
}

// Onto the FE nodes in group order: the same sums on any thread count.
void FeContact::addToNodes(FeModel& fe) const {
  for (std::size_t g = 0; g < groups_.size(); ++g) {
    if (feature_[g] < 0) continue;
    const Feature& f = features_[feature_[g]];
    const Vec3 onFe = -force_[g];
    const Vec3 moment = arm_[g].cross(onFe);
    for (int c = 0; c < f.count; ++c) {
      fe.nodes.force[f.nodes[c]] += weight_[g][c] * onFe;
      if (f.count == 2) fe.nodes.moment[f.nodes[c]] += weight_[g][c] * moment;
    }
  }
}

void FeContact::sharesOfActive(std::vector<FeNodeShare>& out) const {
  out.clear();
  for (std::size_t g = 0; g < groups_.size(); ++g) {
    if (feature_[g] < 0) continue;
    FeNodeShare& r = out.emplace_back();
    r.de = groups_[g].de;
    r.feature = feature_[g];
    const Vec3 onFe = -force_[g];
    const Vec3 moment = arm_[g].cross(onFe);
    for (int a = 0; a < 3; ++a) r.weight[a] = weight_[g][a], r.force[a] = onFe[a], r.moment[a] = moment[a];
  }
}

// The same operations as addToNodes, on the same numbers.
void FeContact::addShares(const std::vector<FeNodeShare>& merged, FeModel& fe) const {
  for (const FeNodeShare& r : merged) {
    const Feature& f = features_[std::size_t(r.feature)];
    const Vec3 onFe(r.force[0], r.force[1], r.force[2]), moment(r.moment[0], r.moment[1], r.moment[2]);
    for (int c = 0; c < f.count; ++c) {
      fe.nodes.force[f.nodes[c]] += r.weight[c] * onFe;
      if (f.count == 2) fe.nodes.moment[f.nodes[c]] += r.weight[c] * moment;
    }
  }
}

void FeContact::selectGroups(const std::vector<std::size_t>& rows) {
  std::vector<int> candidates;
  std::vector<Group> groups;
  for (std::size_t k : rows) {
    Group g = groups_[k];
    candidates.insert(candidates.end(), candidates_.begin() + g.first, candidates_.begin() + g.first + g.count);
    g.first = int(candidates.size()) - g.count;
    groups.push_back(g);
  }
  forEachGroupArray(*this, [&](auto& v) {
    std::decay_t<decltype(v)> out;
    out.reserve(rows.size());
    for (std::size_t k : rows) out.push_back(v[k]);
    v.swap(out);
  });
  groups_ = std::move(groups);
  candidates_ = std::move(candidates);
  indexByDe();
}

void FeContact::keepOwned(const std::vector<std::uint8_t>& owned, bool earlier) {
  std::vector<std::size_t> keep;
  for (std::size_t g = 0; g < groups_.size(); ++g)
    if (owned[groups_[g].de]) keep.push_back(g);
  selectGroups(keep);
  if (!earlier) slidBefore_ = 0;
}

void FeContact::packOwned(std::vector<char>& out) const {
  out.clear();
  put(out, slidBefore_);
  put(out, groups_.size());
  for (const Group& g : groups_) {
    put(out, g);
    for (int c = g.first; c < g.first + g.count; ++c) put(out, candidates_[c]);
  }
  forEachGroupArray(*this, [&](const auto& v) {
    for (const auto& x : v) put(out, x);
  });
}

void FeContact::unpackWhole(const std::vector<char>& all, const std::vector<std::size_t>& offsets) {
  groups_.clear();
  candidates_.clear();
  forEachGroupArray(*this, [](auto& v) { v.clear(); });
  slidBefore_ = 0;
  for (std::size_t r = 0; r + 1 < offsets.size(); ++r) {
    const char* in = all.data() + offsets[r];
    slidBefore_ += take<double>(in);  // the first process's: the others count none
    const auto n = take<std::size_t>(in);
    for (std::size_t k = 0; k < n; ++k) {
      Group g = take<Group>(in);
      g.first = int(candidates_.size());
      for (int c = 0; c < g.count; ++c) candidates_.push_back(take<int>(in));
      groups_.push_back(g);
    }
    forEachGroupArray(*this, [&](auto& v) {
      using T = typename std::decay_t<decltype(v)>::value_type;
      for (std::size_t k = 0; k < n; ++k) v.push_back(take<T>(in));
    });
  }
  // In DE order (each DE's groups came from one process, in part order).
  std::vector<std::size_t> order(groups_.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return groups_[a].de < groups_[b].de; });
  selectGroups(order);
}

ExactSum FeContact::frictionSum() const {
  ExactSum e(slidBefore_);
  for (double w : slid_) e.add(w);
  return e;
}

std::size_t FeContact::active() const {
  return std::size_t(std::count_if(feature_.begin(), feature_.end(), [](int f) { return f >= 0; }));
}

double FeContact::maxOverlap() const {
  double m = 0;
  for (double o : overlap_) m = std::max(m, o);
  return m;
}

ExactSum FeContact::energySum() const {
  ExactSum e;
  for (std::size_t g = 0; g < groups_.size(); ++g) {
    if (feature_[g] < 0) continue;
    const double k = stiffness_[g];
    e.add(0.5 * k * overlap_[g] * overlap_[g]);
    if (params_.shearRatio > 0) e.add(0.5 * shear_[g].squaredNorm() / (params_.shearRatio * k));
  }
  return e;
}

}  // namespace demix

namespace demix {

void FeContact::setBond(const BondLinks& bond) {
  bonded_.clear();
  bondedLink_.clear();
  std::vector<std::size_t> order(bond.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return std::pair(bond.de[a], bond.part[a]) < std::pair(bond.de[b], bond.part[b]);
  });
  for (std::size_t k : order) {
    bonded_.push_back({bond.de[k], bond.part[k]});
    bondedLink_.push_back(int(k));
  }
  bondState_ = &bond.normal;
  findBonds();
}

void FeContact::findBonds() {
  groupBond_.assign(groups_.size(), -1);
  if (!bondState_) return;
  for (std::size_t g = 0; g < groups_.size(); ++g) {
    const std::array<int, 2> key{groups_[g].de, groups_[g].part};
    const auto it = std::lower_bound(bonded_.begin(), bonded_.end(), key);
    if (it != bonded_.end() && *it == key) groupBond_[g] = bondedLink_[std::size_t(it - bonded_.begin())];
  }
}

void FeContact::archive(StateArchive& a) {
  a.expectSize("features", features_.size());
  std::vector<std::array<int, 4>> groups(groups_.size());
  for (std::size_t g = 0; g < groups_.size(); ++g)
    groups[g] = {groups_[g].de, groups_[g].part, groups_[g].first, groups_[g].count};
  a.array("groups", groups);
  if (a.loading()) {
    groups_.resize(groups.size());
    for (std::size_t g = 0; g < groups.size(); ++g) groups_[g] = {groups[g][0], groups[g][1], groups[g][2], groups[g][3]};
  }
  a.array("candidates", candidates_);
  a.array("de_start", deStart_);
  a.array("shear", shear_);
  a.array("force", force_);
  a.array("torque", torque_);
  a.array("overlap", overlap_);
  a.array("friction_work", slid_);
  a.value("friction_work_before", slidBefore_);
  a.array("stiffness", stiffness_);
  a.array("feature", feature_);
  a.array("weight", weight_);
  a.array("arm", arm_);
  a.array("de_at_build", deAtBuild_);
  a.array("fe_at_build", feAtBuild_);
  a.value("rebuilds", rebuilds_);
  a.array("group_bond", groupBond_);
  a.array("group_offset", groupOffset_);
}

}  // namespace demix
