#include "demix/analysis/bar_gauges.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "demix/core/error.hpp"

namespace demix {

CrackGauge::CrackGauge(const FeModel& fe, int part, const Particles& p, double reach, double slice, double merge,
                       double minWidth)
    : part_(part), slice_(slice), merge_(merge), minWidth_(minWidth) {
  if (!(slice > 0) || !(minWidth > 0) || !(reach > 0)) throw InputError("crack gauge: slice, width and reach must be positive");
  const FePart& bar = fe.parts.at(std::size_t(part));
  if (bar.kind != FePart::Kind::Bar) throw InputError("crack gauge: part '" + bar.name + "' is not a bar");
  const int first = bar.firstElement, last = first + bar.elementCount - 1;
  std::vector<double> start(std::size_t(bar.elementCount) + 1, 0.0);  // arc length at each element's first node
  for (int e = first; e <= last; ++e) start[std::size_t(e - first) + 1] = start[std::size_t(e - first)] + fe.beams.length0[e];
  const int bins = std::max(1, int(std::floor(start.back() / slice)));  // the remainder joins the last slice
  perBin_.assign(std::size_t(bins), 0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3& c = p.initialPosition[i];
    double best = reach, s = 0;
    Vec3 t = Vec3::Zero();
    for (int e = first; e <= last; ++e) {
      const Vec3& a = fe.nodes.initialPosition[fe.beams.nodes[e][0]];
      const Vec3 d = fe.nodes.initialPosition[fe.beams.nodes[e][1]] - a;
      const double xi = (c - a).dot(d) / d.squaredNorm();
      if (xi < 0 || xi > 1) continue;  // off this element (beyond the bar's ends: not gauged)
      const double dist = (c - a - xi * d).norm();
      if (dist <= best) best = dist, s = start[std::size_t(e - first)] + xi * fe.beams.length0[e], t = d.normalized();
    }
    if (t.isZero()) continue;
    const int b = std::min(bins - 1, int(s / slice));
    de_.push_back(int(i));
    bin_.push_back(b);
    tangent_.push_back(t);
    ++perBin_[std::size_t(b)];
  }
}

std::vector<TransverseCrack> CrackGauge::cracks(const Particles& p) const {
  std::vector<double> u(perBin_.size(), 0.0);
  for (std::size_t k = 0; k < de_.size(); ++k) {
    const int i = de_[k];
    u[std::size_t(bin_[k])] += (p.position[i] - p.initialPosition[i]).dot(tangent_[k]);
  }
  std::vector<int> filled;  // slices of 3 DEs or more: a mean of one or two is noise
  for (int b = 0; b < int(perBin_.size()); ++b)
    if (perBin_[std::size_t(b)] >= 3) filled.push_back(b), u[std::size_t(b)] /= perBin_[std::size_t(b)];
  // Runs of opening jumps between neighbouring slices, leaving out the end
  // slices: the bar drags the concrete's face layer, which is no crack
  // across the member.
  std::vector<TransverseCrack> runs;
  double sum = 0, weighted = 0;
  auto close = [&] {
    if (sum > 0) runs.push_back({weighted / sum, sum});
    sum = weighted = 0;
  };
  for (std::size_t k = 2; k + 1 < filled.size(); ++k) {
    const int a = filled[k - 1], b = filled[k];
    const double jump = u[std::size_t(b)] - u[std::size_t(a)];
    if (jump >= 0.25 * minWidth_) {
      sum += jump;
      weighted += jump * 0.5 * (a + b + 1) * slice_;  // between the two slices' centres
    } else {
      close();
    }
  }
  close();
  // A crack that branches or zigzags over a DE or two is one crack.
  std::vector<TransverseCrack> found;
  for (const TransverseCrack& r : runs) {
    if (!found.empty() && r.position - found.back().position < merge_) {
      TransverseCrack& c = found.back();
      c.position = (c.position * c.width + r.position * r.width) / (c.width + r.width);
      c.width += r.width;
    } else {
      found.push_back(r);
    }
  }
  std::erase_if(found, [&](const TransverseCrack& c) { return c.width < minWidth_; });
  return found;
}

CrackSpacing crackSpacing(const std::vector<TransverseCrack>& cracks) {
  CrackSpacing s;
  if (cracks.size() < 2) return s;
  s.min = INFINITY;
  for (std::size_t k = 1; k < cracks.size(); ++k) {
    const double d = cracks[k].position - cracks[k - 1].position;
    s.mean += d;
    s.min = std::min(s.min, d);
    s.max = std::max(s.max, d);
  }
  s.mean /= double(cracks.size() - 1);
  return s;
}

std::vector<BarSection> barProfile(const FeModel& fe, const BondLinks& b, int part) {
  const FePart& bar = fe.parts.at(std::size_t(part));
  const double area = std::numbers::pi * bar.radius * bar.radius;
  std::vector<BarSection> rows(std::size_t(bar.elementCount));
  double s = 0;
  for (int k = 0; k < bar.elementCount; ++k) {
    const int e = bar.firstElement + k;
    rows[std::size_t(k)].position = s + 0.5 * fe.beams.length0[e];
    rows[std::size_t(k)].stress = fe.beams.axialForce[e] / area;
    s += fe.beams.length0[e];
  }
  for (std::size_t k = 0; k < b.size(); ++k) {
    if (b.part[k] != part) continue;
    BarSection& r = rows[std::size_t(b.homeElement[k] - bar.firstElement)];
    r.slip += b.slipNow[k];
    ++r.links;
  }
  for (BarSection& r : rows)
    if (r.links) r.slip /= r.links;
  return rows;
}

double meanBondStress(const BondLinks& b, int part) {
  double force = 0, surface = 0;
  for (std::size_t k = 0; k < b.size(); ++k) {
    if (b.part[k] != part) continue;
    force += std::abs(b.slip[k].stress) * b.area[k];
    surface += b.area[k];
  }
  return surface > 0 ? force / surface : 0.0;
}

std::vector<int> bondedBars(const BondLinks& b) {
  std::vector<int> bars(b.part.begin(), b.part.end());
  std::sort(bars.begin(), bars.end());
  bars.erase(std::unique(bars.begin(), bars.end()), bars.end());
  return bars;
}

}  // namespace demix
