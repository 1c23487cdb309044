#include "demix/packing/resolution.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>

namespace demix {

namespace {
struct Face {
  Vec3 a, b, c;
  Vec3 inward;  // unit
};

// Distance along `dir` from `o` to the triangle, Moller-Trumbore; < 0: none.
double rayHit(const Vec3& o, const Vec3& dir, const Face& f) {
  const Vec3 e1 = f.b - f.a, e2 = f.c - f.a;
  const Vec3 p = dir.cross(e2);
  const double det = e1.dot(p);
  if (std::abs(det) < 1e-30) return -1;
  const Vec3 s = o - f.a;
  const double u = s.dot(p) / det;
  if (u < 0 || u > 1) return -1;
  const Vec3 q = s.cross(e1);
  const double v = dir.dot(q) / det;
  if (v < 0 || u + v > 1) return -1;
  return e2.dot(q) / det;
}

// The faces used once by the tets of one group, with their inward normals.
std::vector<Face> boundaryOf(const TetMesh& m, int group) {
  static constexpr int kFace[4][4] = {{1, 2, 3, 0}, {0, 2, 3, 1}, {0, 1, 3, 2}, {0, 1, 2, 3}};
  std::map<std::array<int, 3>, std::pair<int, std::array<int, 4>>> seen;  // sorted nodes -> count, (face, opposite)
  for (std::size_t t = 0; t < m.n_tets(); ++t) {
    if (m.tetGroup[t] != group) continue;
    for (const auto& f : kFace) {
      const auto& n = m.tets[t];
      std::array<int, 3> key{n[f[0]], n[f[1]], n[f[2]]};
      std::sort(key.begin(), key.end());
      auto& e = seen[key];
      ++e.first;
      e.second = {n[f[0]], n[f[1]], n[f[2]], n[f[3]]};
    }
  }
  std::vector<Face> out;
  for (const auto& [key, e] : seen) {
    if (e.first != 1) continue;
    const auto& [i, j, k, opposite] = e.second;
    Face f{m.nodes[i], m.nodes[j], m.nodes[k], (m.nodes[j] - m.nodes[i]).cross(m.nodes[k] - m.nodes[i])};
    if (f.inward.dot(m.nodes[opposite] - f.a) < 0) f.inward = -f.inward;
    const double len = f.inward.norm();
    if (len > 0) out.push_back({f.a, f.b, f.c, f.inward / len});
  }
  return out;
}
}  // namespace

std::vector<VolumeThickness> thinnestParts(const TetMesh& mesh, std::size_t maxFaces) {
  std::vector<int> groups(mesh.tetGroup.begin(), mesh.tetGroup.end());
  std::sort(groups.begin(), groups.end());
  groups.erase(std::unique(groups.begin(), groups.end()), groups.end());
  const double eps = 1e-9 * mesh.bounds().size().norm();
  std::vector<VolumeThickness> out;
  for (int g : groups) {
    const std::vector<Face> faces = boundaryOf(mesh, g);
    const std::size_t stride = std::max<std::size_t>(1, (faces.size() + maxFaces - 1) / std::max<std::size_t>(1, maxFaces));
    double thinnest = HUGE_VAL;
    for (std::size_t f = 0; f < faces.size(); f += stride) {
      const Vec3 o = (faces[f].a + faces[f].b + faces[f].c) / 3.0;
      double exit = HUGE_VAL;  // the ray leaves the volume at the first face it meets
      for (std::size_t h = 0; h < faces.size(); ++h)
        if (h != f)
          if (const double t = rayHit(o, faces[f].inward, faces[h]); t > eps) exit = std::min(exit, t);
      if (exit < HUGE_VAL) thinnest = std::min(thinnest, exit);
    }
    if (thinnest < HUGE_VAL) out.push_back({g, mesh.groupName(3, g), thinnest});
  }
  return out;
}

std::string resolutionWarning(const std::vector<VolumeThickness>& parts, double rmax) {
  std::string out;
  for (const VolumeThickness& v : parts) {
    const double across = v.thickness / rmax;
    if (across >= kConvergedRmaxAcross) continue;
    // Rounded to 0.1, but never up to the threshold itself (18.99: 18.9, not 19.0).
    double shown = std::round(10 * across) / 10;
    if (shown >= kConvergedRmaxAcross) shown = std::floor(10 * across) / 10;
    const std::string which = !v.name.empty() ? "volume '" + v.name + "'"
                              : v.group != 0  ? fmt::format("volume {}", v.group)
                                              : std::string("the volume");
    out += fmt::format("{}{} is {:.3g} m thick where it is thinnest, {:.1f} Rmax: below {:.0f} Rmax the DEM's "
                       "stiffness still depends on the thickness by more than 5 %, so parameters identified on "
                       "another sample do not carry over (docs/validation/resolution.md); use smaller DEs there, or "
                       "say why in packing.accept_thin_members",
                       out.empty() ? "" : "\n", which, v.thickness, shown, kConvergedRmaxAcross);
  }
  return out;
}

}  // namespace demix
