#include "demix/geometry/domain.hpp"

#include "demix/geometry/primitives.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>

namespace demix {

Domain::Domain(const TetMesh& mesh) : mesh_(mesh) {
  double cell = edgeStats(mesh).mean;
  Box3 all = mesh.bounds();
  tetGrid_ = CellGrid(all, cell);
  faceGrid_ = CellGrid(all, cell);
  std::vector<Box3> boxes(mesh.n_tets());
  for (std::size_t t = 0; t < mesh.n_tets(); ++t)
    for (int n : mesh.tets[t]) boxes[t].extend(mesh.nodes[n]);
  tetGrid_.build(boxes);
  tetInverse_.resize(mesh.n_tets());
  for (std::size_t t = 0; t < mesh.n_tets(); ++t) {
    const auto& q = mesh.tets[t];
    Eigen::Matrix3d T;
    T.col(0) = mesh.nodes[q[1]] - mesh.nodes[q[0]];
    T.col(1) = mesh.nodes[q[2]] - mesh.nodes[q[0]];
    T.col(2) = mesh.nodes[q[3]] - mesh.nodes[q[0]];
    tetInverse_[t] = T.inverse();
  }
  boxes.assign(mesh.boundaryFaces.size(), Box3{});
  faceNormal_.resize(mesh.boundaryFaces.size());
  for (std::size_t f = 0; f < mesh.boundaryFaces.size(); ++f) {
    const auto& q = mesh.boundaryFaces[f];
    for (int n : q) boxes[f].extend(mesh.nodes[n]);
    const Vec3 &a = mesh.nodes[q[0]], &b = mesh.nodes[q[1]], &c = mesh.nodes[q[2]];
    faceNormal_[f] = (b - a).cross(c - a).normalized();
  }
  faceGrid_.build(boxes);
  stamp_.assign(mesh.boundaryFaces.size(), 0);
}

void Domain::nextQuery() const {
  if (++query_ == 0) {  // wrapped: clear the stamps once
    std::fill(stamp_.begin(), stamp_.end(), 0);
    query_ = 1;
  }
}

int Domain::locate(const Vec3& p) const {
  const auto c = tetGrid_.cellOf(p);
  const auto d = tetGrid_.dims();
  if (c[0] < 0 || c[1] < 0 || c[2] < 0 || c[0] >= d[0] || c[1] >= d[1] || c[2] >= d[2]) return -1;
  std::size_t cell = tetGrid_.flat(c[0], c[1], c[2]);
  for (auto it = tetGrid_.begin(cell); it != tetGrid_.end(cell); ++it) {
    Vec3 l = tetInverse_[*it] * (p - mesh_.nodes[mesh_.tets[*it][0]]);
    constexpr double tol = 1e-10;
    if (l.minCoeff() >= -tol && l.sum() <= 1 + tol) return *it;
  }
  return -1;
}

void Domain::facesNear(const Vec3& p, double reach, std::vector<std::pair<double, int>>& out) const {
  out.clear();
  nextQuery();
  faceGrid_.forEachInBox(p - Vec3::Constant(reach), p + Vec3::Constant(reach), [&](int f) {
    if (stamp_[f] == query_) return;
    stamp_[f] = query_;
    const auto& q = mesh_.boundaryFaces[f];
    double d = (closestPointOnTriangle(p, mesh_.nodes[q[0]], mesh_.nodes[q[1]], mesh_.nodes[q[2]]) - p).norm();
    if (d <= reach) out.emplace_back(d, f);
  });
  std::sort(out.begin(), out.end());
}

BoundaryDistance Domain::nearestBoundary(const Vec3& p, double reach) const {
  BoundaryDistance best;
  nextQuery();
  double best2 = reach * reach;
  faceGrid_.forEachInBox(p - Vec3::Constant(reach), p + Vec3::Constant(reach), [&](int f) {
    if (stamp_[f] == query_) return;
    stamp_[f] = query_;
    const auto& q = mesh_.boundaryFaces[f];
    Vec3 c = closestPointOnTriangle(p, mesh_.nodes[q[0]], mesh_.nodes[q[1]], mesh_.nodes[q[2]]);
    double d2 = (c - p).squaredNorm();
    if (d2 <= best2) {
      best2 = d2;
      best.closest = c;
      best.face = f;
    }
  });
  if (best.face >= 0) best.distance = std::sqrt(best2);
  return best;
}

}  // namespace demix
