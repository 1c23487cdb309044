#include "demix/coupling/bond_links.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "demix/core/error.hpp"

namespace demix {

template <>
struct RowLayout<BondSlipState> : DoublesRow<BondSlipState> {};

namespace {

// xi of the orthogonal projection of c on the element's chord (unclamped).
double projection(const FeModel& fe, int e, const Vec3& c) {
  const Vec3& a = fe.nodes.position[fe.beams.nodes[e][0]];
  const Vec3 d = fe.nodes.position[fe.beams.nodes[e][1]] - a;
  return (c - a).dot(d) / d.squaredNorm();
}

Vec3 pointOn(const FeModel& fe, int e, double xi) {
  const Vec3& a = fe.nodes.position[fe.beams.nodes[e][0]];
  return a + xi * (fe.nodes.position[fe.beams.nodes[e][1]] - a);
}

// Slide P_N from element e to where the DE centre projects now: onto a
// neighbour of the same bar past a node, onto the joint in the wedge of a
// bend (it projects onto neither), clamped at the bar's ends.
void slide(const FeModel& fe, const FePart& bar, const Vec3& c, int& e, double& xi) {
  const int first = bar.firstElement, last = bar.firstElement + bar.elementCount - 1;
  xi = projection(fe, e, c);
  for (int guard = 0; guard < bar.elementCount; ++guard) {
    if (xi < 0 && e > first) {
      const double back = projection(fe, e - 1, c);
      if (back > 1) { xi = 0; break; }  // the wedge: on the joint
      --e, xi = back;
    } else if (xi > 1 && e < last) {
      const double ahead = projection(fe, e + 1, c);
      if (ahead < 0) { xi = 1; break; }
      ++e, xi = ahead;
    } else {
      break;
    }
  }
  xi = std::clamp(xi, 0.0, 1.0);
}

double elementLength(const FeModel& fe, int e) {
  return (fe.nodes.position[fe.beams.nodes[e][1]] - fe.nodes.position[fe.beams.nodes[e][0]]).norm();
}

}  // namespace

void BondLinks::archive(StateArchive& a) {
  a.expectSize("count", size());
  a.constant("de", de);
  a.constant("part", part);
  a.constant("home_element", homeElement);
  a.constant("home_parameter", homeParameter);
  a.constant("rest_distance", restDistance);
  a.constant("area", area);
  a.array("element", element);
  a.array("parameter", parameter);
  a.array("slip_state", slip);
  std::vector<double> offset(normal.size());
  std::vector<std::uint8_t> broken(normal.size());
  for (std::size_t k = 0; k < normal.size(); ++k) offset[k] = normal[k].plasticOffset, broken[k] = normal[k].broken;
  a.array("plastic_offset", offset);
  a.array("broken", broken);
  if (a.loading()) {
    if (offset.size() != size() || broken.size() != size()) a.fail("broken", "one entry per link expected");
    for (std::size_t k = 0; k < normal.size(); ++k) normal[k] = {offset[k], broken[k] != 0};
  }
  a.array("released", released);
  a.array("force_on_de", forceOnDe);
  a.array("node_force", nodeForce);
  a.array("slip", slipNow);
  a.array("normal_force", normalForce);
  a.array("opening", openingNow);
  a.array("work", work);
}

BondParams bondParams(const FeBondSpec& spec) {
  BondParams b;
  b.interactionFactor = spec.interactionFactor;
  if (spec.fck > 0 && spec.smooth) {
    b.envelope = BondSlipEnvelope::modelCode2010Smooth(spec.fck, spec.goodBond ? BondCondition::Good : BondCondition::Other);
  } else if (spec.fck > 0) {
    b.envelope = BondSlipEnvelope::modelCode2010(spec.fck, spec.confined ? BondConfinement::Confined : BondConfinement::Unconfined,
                                                 spec.goodBond ? BondCondition::Good : BondCondition::Other,
                                                 spec.clearRibSpacing);
  } else {
    b.envelope = {spec.tauMax, spec.s1, spec.s2, spec.s3, spec.alpha, spec.tauF};
  }
  b.slipStiffness = spec.slipStiffness;
  b.normalStiffness = spec.normalStiffness;
  b.tensileStrength = spec.tensileStrength;
  b.compressiveStrength = spec.compressiveStrength;
  b.within = spec.within;
  b.bars = spec.bars;
  return b;
}

BondLinks createBondLinks(const FeModel& fe, const Particles& p, const std::vector<BondParams>& laws) {
  BondLinks b;
  b.laws = laws;
  b.lawOfPart.assign(fe.parts.size(), -1);
  for (std::size_t l = 0; l < laws.size(); ++l) {
    const BondParams& params = laws[l];
    const std::string where = laws.size() > 1 ? "bond law " + std::to_string(l + 1) : "bond";
    params.envelope.validate(where);
    if (!(params.interactionFactor > 0)) throw InputError(where + ": the interaction factor lambda_a must be positive");
    if (!(params.slipStiffness > 0 && params.normalStiffness > 0))
      throw InputError(where + ": the slip and normal stiffnesses must be positive");
    for (const std::string& name : params.bars) {
      std::size_t k = 0;
      while (k < fe.parts.size() && !(fe.parts[k].kind == FePart::Kind::Bar && fe.parts[k].name == name)) ++k;
      if (k == fe.parts.size()) throw InputError(where + ": no bar is named '" + name + "'");
      if (b.lawOfPart[k] >= 0) throw InputError(where + ": bar '" + name + "' already has a bond law");
      b.lawOfPart[k] = int(l);
    }
  }
  for (std::size_t l = 0; l < laws.size(); ++l)  // the law for every other bar
    if (laws[l].bars.empty())
      for (std::size_t k = 0; k < fe.parts.size(); ++k)
        if (fe.parts[k].kind == FePart::Kind::Bar && b.lawOfPart[k] < 0) b.lawOfPart[k] = int(l);
  for (std::size_t k = 0; k < fe.parts.size(); ++k) {
    const FePart& bar = fe.parts[k];
    if (b.lawOfPart[k] < 0) continue;
    const BondParams& params = laws[std::size_t(b.lawOfPart[k])];
    const double reach = params.interactionFactor * bar.radius;
    const int first = bar.firstElement, last = first + bar.elementCount - 1;
    std::size_t linked = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const Vec3& c = p.position[i];
      if (params.within && ((c.array() < params.within->lo.array()).any() || (c.array() > params.within->hi.array()).any()))
        continue;
      int best = -1;
      double bestDistance = std::numeric_limits<double>::infinity(), bestXi = 0;
      // Candidates: an orthogonal projection onto an element, or a joint whose
      // wedge holds the centre (past the end of one element, before the
      // start of the next). The nearest wins; the first of equals, so a DE
      // over a node gets one link, not two.
      double previous = 0;  // xi on the element before
      for (int e = first; e <= last; ++e) {
        const double xi = projection(fe, e, c);
        double at = -1;
        if (xi >= 0 && xi <= 1) at = xi;
        else if (xi < 0 && e > first && previous > 1) at = 0;  // the joint with the element before
        previous = xi;
        if (at < 0) continue;
        const double d = (c - pointOn(fe, e, at)).norm();
        if (d < bestDistance) best = e, bestDistance = d, bestXi = at;
      }
      if (best < 0 || bestDistance > reach) continue;
      b.de.push_back(int(i));
      b.part.push_back(int(k));
      b.homeElement.push_back(best);
      b.homeParameter.push_back(bestXi);
      b.restDistance.push_back(bestDistance);
      ++linked;
    }
    if (!linked)
      throw InputError("fem.bar '" + bar.name + "': no concrete DE lies within D_int = " + std::to_string(reach) +
                       " m of its axis: no bond link (raise lambda_a, or check that the bar lies in the concrete)");
  }
  const std::size_t n = b.size();
  b.element = b.homeElement;
  b.parameter = b.homeParameter;
  // Each element's surface pi d L, shared among its links by DE radius. An
  // element with no link, between a bar's first and last linked ones, gives
  // its surface to the nearest element with links (the earlier of two), so
  // that the links stand for the whole bonded surface.
  std::vector<double> radiusSum(fe.beams.size(), 0.0), surface(fe.beams.size(), 0.0);
  for (std::size_t k = 0; k < n; ++k) radiusSum[b.homeElement[k]] += p.radius[b.de[k]];
  for (std::size_t k = 0; k < fe.parts.size(); ++k) {
    const FePart& bar = fe.parts[k];
    if (b.lawOfPart[k] < 0) continue;
    std::vector<int> linked;
    for (int e = bar.firstElement; e < bar.firstElement + bar.elementCount; ++e)
      if (radiusSum[e] > 0) linked.push_back(e);
    for (int e = linked.front(); e <= linked.back(); ++e) {
      const auto next = std::lower_bound(linked.begin(), linked.end(), e);  // *next >= e; e > front if *next != e
      const int to = *next == e || e - next[-1] > *next - e ? *next : next[-1];
      surface[to] += std::numbers::pi * 2 * bar.radius * fe.beams.length0[e];
    }
  }
  b.area.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const int e = b.homeElement[k];
    b.area[k] = surface[e] * p.radius[b.de[k]] / radiusSum[e];
  }
  b.slip.assign(n, {});
  b.normal.assign(n, {});
  b.released.assign(n, 0);
  b.forceOnDe.assign(n, Vec3::Zero());
  b.nodeForce.assign(n, {Vec3::Zero(), Vec3::Zero()});
  b.slipNow.assign(n, 0.0);
  b.normalForce.assign(n, 0.0);
  b.openingNow.assign(n, 0.0);
  b.work.assign(n, 0.0);
  b.deStart.assign(p.size() + 1, 0);
  for (int i : b.de) ++b.deStart[i + 1];
  for (std::size_t i = 0; i < p.size(); ++i) b.deStart[i + 1] += b.deStart[i];
  b.deLinks.resize(n);
  std::vector<int> fill(b.deStart.begin(), b.deStart.end() - 1);
  for (std::size_t k = 0; k < n; ++k) b.deLinks[fill[b.de[k]]++] = int(k);
  return b;
}

void computeBondForces(BondLinks& b, const Particles& p, FeModel& fe) {
  computeBondLinkForces(b, p, fe);
  addBondNodeForces(b, fe);
}

void computeBondLinkForces(BondLinks& b, const Particles& p, const FeModel& fe, const std::vector<std::uint8_t>& owned) {
  const auto n = std::ptrdiff_t(b.size());
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t k = 0; k < n; ++k) {
    if (!owned.empty() && !owned[b.de[k]]) continue;
    if (b.released[k]) {  // gone for good (below)
      b.forceOnDe[k].setZero();
      b.nodeForce[k] = {Vec3::Zero(), Vec3::Zero()};
      continue;
    }
    const FePart& bar = fe.parts[b.part[k]];
    const BondParams& q = b.laws[std::size_t(b.lawOfPart[b.part[k]])];
    const Vec3& c = p.position[b.de[k]];
    int& e = b.element[k];
    double& xi = b.parameter[k];
    slide(fe, bar, c, e, xi);
    // Slip along the bar, P_S -> P_N, over the current element lengths.
    const int h = b.homeElement[k];
    double u = (xi * elementLength(fe, e)) - (b.homeParameter[k] * elementLength(fe, h));
    for (int j = std::min(h, e); j < std::max(h, e); ++j) u += (e > h ? 1.0 : -1.0) * elementLength(fe, j);
    const Vec3 a = fe.nodes.position[fe.beams.nodes[e][0]];
    const Vec3 chord = fe.nodes.position[fe.beams.nodes[e][1]] - a;
    const double length = chord.norm();
    const Vec3 t = chord / length;
    const Vec3 offset = c - (a + xi * chord);
    const double dist = offset.norm();
    const Vec3 nrm = dist > 1e-12 * length ? Vec3(offset / dist) : Vec3(t.unitOrthogonal());
    const double A = b.area[k];
    const double tauOld = b.slip[k].stress, fnOld = b.normalForce[k];
    const double fn = bondNormalForce(q.normalStiffness * A, q.tensileStrength * A, q.compressiveStrength * A,
                                      dist - b.restDistance[k], b.normal[k]);
    // Broken in tension, a link keeps its shear spring while its DE stays
    // within D_int of the axis (the seed keeps the two laws independent,
    // and the pull-outs' bond depends on it). A DE beyond D_int has left the
    // bar: the link goes for good, what its shear spring held is
    // dissipated, and the DE-FE contact takes over. Kept, it tied DEs
    // flung half a metre away in the beam's impact to the bar.
    if (b.normal[k].broken && dist > q.interactionFactor * bar.radius) {
      b.released[k] = 1;
      b.slip[k].stress = 0;
    }
    const double fs =  // on the DE, along t
        b.released[k] ? 0.0 : -bondSlipStress(q.envelope, q.slipStiffness, u, b.slip[k]) * A;
    const Vec3 onDe = -fn * nrm + fs * t;
    // The bar takes -onDe at P_N by the lever rule, and the pair R_n = -R_m
    // = (h F_S / L) n that balances the moment of F_S about the axis.
    const Vec3 pair = (dist * fs / length) * nrm;
    b.forceOnDe[k] = onDe;
    b.nodeForce[k] = {-(1 - xi) * onDe - pair, -xi * onDe + pair};
    const double opening = dist - b.restDistance[k];
    b.work[k] += 0.5 * (tauOld + b.slip[k].stress) * A * (u - b.slipNow[k]) +
                 0.5 * (fnOld + fn) * (opening - b.openingNow[k]);
    b.slipNow[k] = u;
    b.normalForce[k] = fn;
    b.openingNow[k] = opening;
  }
}

void addBondNodeForces(const BondLinks& b, FeModel& fe) {
  for (std::size_t k = 0; k < b.size(); ++k) {  // in link order: the same sums on any thread count
    const auto& nodes = fe.beams.nodes[b.element[k]];
    fe.nodes.force[nodes[0]] += b.nodeForce[k][0];
    fe.nodes.force[nodes[1]] += b.nodeForce[k][1];
  }
}

ExactSum bondDissipation(const BondLinks& b, const std::vector<std::uint8_t>& owned) {
  ExactSum w;
  for (std::size_t k = 0; k < b.size(); ++k)
    if (owned.empty() || owned[b.de[k]]) w.add(b.work[k]);
  w += bondEnergy(b, owned).negate();
  return w;
}

ExactSum bondEnergy(const BondLinks& b, const std::vector<std::uint8_t>& owned) {
  ExactSum e;
  for (std::size_t k = 0; k < b.size(); ++k) {
    if (!owned.empty() && !owned[b.de[k]]) continue;
    const BondParams& q = b.laws[std::size_t(b.lawOfPart[b.part[k]])];
    const double A = b.area[k];
    const double fs = b.slip[k].stress * A;
    e.add(0.5 * b.normalForce[k] * b.normalForce[k] / (q.normalStiffness * A));
    e.add(0.5 * fs * fs / (q.slipStiffness * A));
  }
  return e;
}

}  // namespace demix
