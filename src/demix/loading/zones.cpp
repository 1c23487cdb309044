#include "demix/loading/zones.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "demix/core/error.hpp"
#include "demix/core/ramp.hpp"
#include "demix/geometry/domain.hpp"

namespace demix {

namespace {

int faceAxis(const std::string& face) { return face[0] - 'x'; }
bool faceIsMax(const std::string& face) { return face.substr(1) == "max"; }
}  // namespace

double Zone::forceProfile(double t) const {
  return rampShape(t - forceStart, forceDuration);
}

double Zone::profile(double t) const {
  return velocityMode ? rampTravel(t - start, duration) : rampShape(t - start, duration);
}

Zone makeZone(const ZoneSpec& s, const Particles& p, const TetMesh* mesh) {
  Zone z;
  z.name = s.name;
  z.imposed = s.imposed;
  z.displacement = s.displacement;
  z.gradient = s.gradient;
  z.centre = s.centre;
  z.velocityMode = s.velocityMode;
  z.start = s.start;
  z.forceControlled = s.forceControlled;
  z.force = s.force;
  z.forceDuration = s.forceDuration >= 0 ? s.forceDuration : s.duration;
  z.forceStart = s.forceStart >= 0 ? s.forceStart : s.start;
  z.duration = s.duration;
  z.stroke = s.stroke;
  z.forceUntil = s.forceUntil >= 0 ? s.forceUntil : std::numeric_limits<double>::infinity();
  Box3 box;
  for (std::size_t i = 0; i < p.size(); ++i) {
    box.extend(p.position[i] - Vec3::Constant(p.radius[i]));
    box.extend(p.position[i] + Vec3::Constant(p.radius[i]));
  }
  std::string what;
  if (!s.face.empty()) {
    std::vector<char> in(p.size(), 0);
    for (std::size_t from = 0; from < s.face.size();) {
      const std::size_t to = std::min(s.face.find('+', from), s.face.size());
      const std::string f = s.face.substr(from, to - from);
      const int a = faceAxis(f);
      const bool hi = faceIsMax(f);
      for (std::size_t i = 0; i < p.size(); ++i) {
        const double depth = hi ? box.hi[a] - p.position[i][a] : p.position[i][a] - box.lo[a];
        if (depth < s.thickness) in[i] = 1;
      }
      if (from == 0) {  // stresses refer to the first face's section
        const Vec3 size = box.size();
        z.area = size[(a + 1) % 3] * size[(a + 2) % 3];
      }
      from = to + 1;
    }
    for (std::size_t i = 0; i < p.size(); ++i)
      if (in[i]) z.members.push_back(int(i));
    what = "face " + s.face + ", thickness " + std::to_string(s.thickness) + " m";
  } else {
    if (!mesh) throw InputError(s.source + ": zone '" + s.name + "' names a mesh group but no mesh is at hand");
    const PhysicalGroup* g = nullptr;
    for (const auto& pg : mesh->groups)
      if (pg.name == s.group) g = &pg;
    if (!g) throw InputError(s.source + ": zone '" + s.name + "': the mesh has no physical group '" + s.group + "'");
    if (g->dim == 3) {
      for (std::size_t i = 0; i < p.size(); ++i)
        if (p.group[i] == g->tag) z.members.push_back(int(i));
    } else {
      Domain dom(*mesh);
      for (std::size_t i = 0; i < p.size(); ++i) {
        std::vector<std::pair<double, int>> near;
        dom.facesNear(p.position[i], s.thickness + p.radius[i], near);
        for (auto [d, f] : near)
          if (mesh->faceGroup[f] == g->tag && d - p.radius[i] < s.thickness) {
            z.members.push_back(int(i));
            break;
          }
      }
      for (std::size_t f = 0; f < mesh->boundaryFaces.size(); ++f) {
        if (mesh->faceGroup[f] != g->tag) continue;
        const auto& q = mesh->boundaryFaces[f];
        z.area += 0.5 * (mesh->nodes[q[1]] - mesh->nodes[q[0]]).cross(mesh->nodes[q[2]] - mesh->nodes[q[0]]).norm();
      }
    }
    what = "group " + s.group;
  }
  if (s.within) {
    std::vector<int> kept;
    for (int i : z.members) {
      const Vec3& c = p.position[i];
      if ((c.array() >= s.within->lo.array()).all() && (c.array() <= s.within->hi.array()).all()) kept.push_back(i);
    }
    z.members = std::move(kept);
    what += ", within its box";
  }
  if (z.members.empty())
    throw InputError(s.source + ": zone '" + s.name + "' selects no DE (" + what + "); widen its thickness");
  for (int i : z.members) z.mass += p.mass[i];
  return z;
}

}  // namespace demix
