#include "demix/mesh/tet_mesh.hpp"

#include <algorithm>
#include <numeric>
#include <string>
#include <tuple>
#include <utility>
#include <unordered_map>

#include "demix/core/error.hpp"

namespace demix {

namespace {
double signedVolume(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  return (b - a).dot((c - a).cross(d - a)) / 6.0;
}
std::uint64_t faceKey(std::array<int, 3> f) {
  std::sort(f.begin(), f.end());
  return (std::uint64_t(f[0]) << 42) ^ (std::uint64_t(f[1]) << 21) ^ std::uint64_t(f[2]);
}
}  // namespace

void TetMesh::finalize(const std::string& source) {
  if (tets.empty()) throw InputError(source + ": the mesh holds no tetrahedra (expected a 3D tetrahedral mesh)");
  if (tetGroup.size() != tets.size()) tetGroup.assign(tets.size(), 0);
  if (tetTag.size() != tets.size()) tetTag.clear();
  for (std::size_t n = 0; n < nodes.size(); ++n)
    if (!(nodes[n].cwiseAbs().maxCoeff() <= 1e9))  // [m]; NaN fails too
      throw InputError(source + ": node " + std::to_string(n + 1) + " lies " +
                       (nodes[n].allFinite() ? "more than 1e9 m from the origin" : "at a non-finite coordinate"));
  Box3 box = bounds();
  double scale = box.size().maxCoeff();
  for (std::size_t t = 0; t < tets.size(); ++t) {
    auto& q = tets[t];
    for (int n : q)
      if (n < 0 || std::size_t(n) >= nodes.size())
        throw InputError(source + ": " + tetName(t) + " refers to a missing node");
    double v = signedVolume(nodes[q[0]], nodes[q[1]], nodes[q[2]], nodes[q[3]]);
    if (!(std::abs(v) > 1e-14 * scale * scale * scale))
      throw InputError(source + ": " + tetName(t) + " has zero volume (degenerate: its four nodes are coplanar or "
                       "repeated)");
    if (v < 0) std::swap(q[2], q[3]);
  }
  // A tet listed twice would count its volume twice and pad it twice.
  {
    std::vector<std::pair<std::array<int, 4>, std::size_t>> byNodes(tets.size());
    for (std::size_t t = 0; t < tets.size(); ++t) {
      byNodes[t] = {tets[t], t};
      std::sort(byNodes[t].first.begin(), byNodes[t].first.end());
    }
    std::sort(byNodes.begin(), byNodes.end());
    for (std::size_t k = 1; k < byNodes.size(); ++k)
      if (byNodes[k].first == byNodes[k - 1].first)
        throw InputError(source + ": " + tetName(byNodes[k - 1].second) + " and " + tetName(byNodes[k].second) +
                         " have the same four nodes (a tetrahedron listed twice)");
  }
  // Boundary = faces seen once. Face i of a positive tet is opposite node i;
  // these node orders make each face's normal point out of the tet.
  static constexpr int kFace[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};
  std::unordered_map<std::uint64_t, std::pair<std::array<int, 3>, int>> seen;
  seen.reserve(tets.size() * 4);
  for (const auto& q : tets)
    for (const auto& f : kFace) {
      std::array<int, 3> tri{q[f[0]], q[f[1]], q[f[2]]};
      auto [it, fresh] = seen.try_emplace(faceKey(tri), tri, 0);
      ++it->second.second;
    }
  std::vector<std::array<int, 3>> surface;
  for (auto& [key, v] : seen)
    if (v.second == 1) surface.push_back(v.first);
  // Deterministic order regardless of hashing.
  std::sort(surface.begin(), surface.end());
  // Carry over surface tags given for boundary faces (e.g. from a .msh file).
  std::unordered_map<std::uint64_t, int> tagOf;
  for (std::size_t i = 0; i < boundaryFaces.size() && i < faceGroup.size(); ++i)
    tagOf[faceKey(boundaryFaces[i])] = faceGroup[i];
  boundaryFaces = std::move(surface);
  faceGroup.assign(boundaryFaces.size(), 0);
  for (std::size_t i = 0; i < boundaryFaces.size(); ++i)
    if (auto it = tagOf.find(faceKey(boundaryFaces[i])); it != tagOf.end()) faceGroup[i] = it->second;
}

void TetMesh::sortCanonically() {
  std::vector<int> order(nodes.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    const Vec3 &p = nodes[a], &q = nodes[b];
    return std::tie(p.x(), p.y(), p.z()) < std::tie(q.x(), q.y(), q.z());
  });
  std::vector<int> newIndex(nodes.size());
  std::vector<Vec3> sorted(nodes.size());
  for (std::size_t k = 0; k < order.size(); ++k) {
    newIndex[order[k]] = int(k);
    sorted[k] = nodes[order[k]];
  }
  nodes = std::move(sorted);
  // Cells keep their orientation (a cyclic shift of a face, an even one of a tet).
  auto byNodes = [&](auto& cells, std::vector<int>& group, std::vector<std::size_t>* tags) {
    for (auto& c : cells)
      for (int& n : c) n = newIndex[n];
    std::vector<std::size_t> idx(cells.size());
    std::iota(idx.begin(), idx.end(), std::size_t(0));
    auto key = [&](std::size_t i) {
      auto k = cells[i];
      std::sort(k.begin(), k.end());
      return k;
    };
    std::sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return key(a) < key(b); });
    auto c2 = cells;
    auto g2 = group;
    for (std::size_t k = 0; k < idx.size(); ++k) {
      c2[k] = cells[idx[k]];
      g2[k] = group[idx[k]];
    }
    cells = std::move(c2);
    group = std::move(g2);
    if (tags && tags->size() == idx.size()) {
      auto t2 = *tags;
      for (std::size_t k = 0; k < idx.size(); ++k) t2[k] = (*tags)[idx[k]];
      *tags = std::move(t2);
    }
  };
  byNodes(tets, tetGroup, &tetTag);
  byNodes(boundaryFaces, faceGroup, nullptr);
}

double TetMesh::tetVolume(std::size_t t) const {
  const auto& q = tets[t];
  return signedVolume(nodes[q[0]], nodes[q[1]], nodes[q[2]], nodes[q[3]]);
}

double TetMesh::volume() const {
  double v = 0;
  for (std::size_t t = 0; t < tets.size(); ++t) v += tetVolume(t);
  return v;
}

Box3 TetMesh::bounds() const {
  Box3 b;
  for (const auto& p : nodes) b.extend(p);
  return b;
}

std::vector<std::array<int, 2>> TetMesh::edges() const {
  std::vector<std::array<int, 2>> e;
  e.reserve(tets.size() * 6);
  for (const auto& q : tets)
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j) e.push_back({std::min(q[i], q[j]), std::max(q[i], q[j])});
  std::sort(e.begin(), e.end());
  e.erase(std::unique(e.begin(), e.end()), e.end());
  return e;
}

std::string TetMesh::tetName(std::size_t t) const {
  return t < tetTag.size() ? "element " + std::to_string(tetTag[t]) : "tetrahedron " + std::to_string(t + 1);
}

std::string TetMesh::groupName(int dim, int tag) const {
  for (const auto& g : groups)
    if (g.dim == dim && g.tag == tag) return g.name;
  return "";
}

EdgeStats edgeStats(const TetMesh& mesh) {
  EdgeStats s;
  auto e = mesh.edges();
  if (e.empty()) return s;
  s.min = 1e300;
  double sum = 0;
  for (auto [a, b] : e) {
    double l = (mesh.nodes[a] - mesh.nodes[b]).norm();
    s.min = std::min(s.min, l);
    s.max = std::max(s.max, l);
    sum += l;
  }
  s.count = e.size();
  s.mean = sum / double(e.size());
  return s;
}

}  // namespace demix
