#include "demix/packing/metrics.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "demix/geometry/domain.hpp"
#include "demix/geometry/pair_search.hpp"
#include "demix/geometry/primitives.hpp"

namespace demix {

namespace {
constexpr double kPi = std::numbers::pi;
constexpr int kAxes[3][2] = {{0, 1}, {1, 2}, {0, 2}};
constexpr const char* kPlane[3] = {"XY", "YZ", "XZ"};
}  // namespace

Rosette rosetteOf(const std::vector<Vec3>& dirs, int plane, int bins) {
  Rosette r;
  r.plane = kPlane[plane];
  r.binCount.assign(bins, 0.0);
  const int a = kAxes[plane][0], b = kAxes[plane][1];
  double fxx = 0, fxy = 0, fyy = 0;
  for (const auto& d : dirs) {
    double u = d[a], v = d[b], l = std::hypot(u, v);
    if (l < 1e-9) continue;
    u /= l;
    v /= l;
    // Links have no sense: fold the angle into [0, pi).
    double t = std::atan2(v, u);
    if (t < 0) t += kPi;
    if (t >= kPi) t -= kPi;
    int k = std::min(bins - 1, int(t / kPi * bins));
    r.binCount[k] += 1;
    fxx += u * u;
    fxy += u * v;
    fyy += v * v;
    ++r.projected;
  }
  if (r.projected == 0) return r;
  double tr = fxx + fyy;
  double dev = std::sqrt(0.25 * (fxx - fyy) * (fxx - fyy) + fxy * fxy);
  r.anisotropy = 2 * dev / tr;
  double mean = double(r.projected) / bins, var = 0;
  for (double c : r.binCount) var += (c - mean) * (c - mean);
  r.binVariation = std::sqrt(var / bins) / mean;
  return r;
}

PackingMetrics computeMetrics(const Assembly& a, const TetMesh* mesh, const MetricsOptions& o) {
  PackingMetrics m;
  m.count = a.size();
  m.interactionRange = o.interactionRange;
  if (a.size() == 0) return m;
  m.rmin = *std::min_element(a.radius.begin(), a.radius.end());
  m.rmax = *std::max_element(a.radius.begin(), a.radius.end());
  for (double r : a.radius) m.rmean += r;
  m.rmean /= double(a.size());
  m.sphereVolume = a.sphereVolume();

  // Radius histogram over [rmin, rmax] of the assembly.
  m.histogram.assign(o.radiusBins, 0);
  double w = (m.rmax - m.rmin) / o.radiusBins;
  for (int k = 0; k <= o.radiusBins; ++k) m.histogramEdges.push_back(m.rmin + k * w);
  for (double r : a.radius) m.histogram[w > 0 ? std::min(o.radiusBins - 1, int((r - m.rmin) / w)) : 0]++;

  // Links within the interaction range, touching pairs, overlaps, orientations.
  auto links = findPairs(a.center, a.radius, o.interactionRange);
  m.links = links.size();
  m.coordination = 2.0 * double(links.size()) / double(a.size());
  std::vector<Vec3> dirs;
  dirs.reserve(links.size());
  Eigen::Matrix3d fabric = Eigen::Matrix3d::Zero();
  std::size_t touching = 0;
  for (auto [i, j] : links) {
    Vec3 d = a.center[j] - a.center[i];
    double l = d.norm(), s = a.radius[i] + a.radius[j];
    if (l < s * (1 + 1e-3)) ++touching;
    m.maxOverlap = std::max(m.maxOverlap, (s - l) / s);
    Vec3 n = d / l;
    dirs.push_back(n);
    fabric += n * n.transpose();
  }
  if (o.interactionRange < 1 + 1e-3) {
    // The search range is shorter than the touching tolerance: count apart.
    touching = findPairs(a.center, a.radius, 1 + 1e-3).size();
  }
  m.contactCoordination = 2.0 * double(touching) / double(a.size());
  if (!links.empty()) {
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(fabric / double(links.size()));
    for (int k = 0; k < 3; ++k) m.fabricEigen[k] = es.eigenvalues()[k];
  }
  for (int p = 0; p < 3; ++p) m.rosettes[p] = rosetteOf(dirs, p, o.angleBins);

  if (mesh) {
    m.domainVolume = mesh->volume();
    m.solidFraction = m.sphereVolume / m.domainVolume;
    // Probe: a sphere around the most interior mesh node or tet centroid, kept clear of the
    // wall effect by 2 rmax, as large as 10 rmax.
    Domain domain(*mesh);
    double bestDepth = 0;
    Vec3 probe = Vec3::Zero();
    double reach = 20 * m.rmax;
    std::vector<Vec3> sites = mesh->nodes;
    for (const auto& q : mesh->tets)
      sites.push_back(0.25 * (mesh->nodes[q[0]] + mesh->nodes[q[1]] + mesh->nodes[q[2]] + mesh->nodes[q[3]]));
    for (const auto& p : sites) {
      if (domain.locate(p) < 0) continue;
      double d = std::min(domain.nearestBoundary(p, reach).distance, reach);
      if (d > bestDepth) {
        bestDepth = d;
        probe = p;
      }
    }
    m.probeRadius = std::min(bestDepth - 2 * m.rmax, 10 * m.rmax);
    if (m.probeRadius > 2 * m.rmax) {
      double inside = 0;
      for (std::size_t i = 0; i < a.size(); ++i)
        inside += lensVolume((a.center[i] - probe).norm(), a.radius[i], m.probeRadius);
      m.probeSolidFraction = inside / (4.0 / 3.0 * kPi * std::pow(m.probeRadius, 3));
    } else {
      m.probeRadius = 0;
    }
  }
  return m;
}

}  // namespace demix
