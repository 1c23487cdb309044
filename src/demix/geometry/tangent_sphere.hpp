#pragma once
// Spheres tangent to given spheres and planes: the closed-form core of the
// geometric padding algorithm (Jerier et al.).
#include <array>

#include "demix/core/vec3.hpp"

namespace demix {

/// Something a new sphere of radius R must touch from outside:
/// a sphere (|x - point| = R + radius) or a plane (normal . (x - point) = R,
/// normal of unit length pointing into the free side).
struct Tangency {
  Vec3 point;
  Vec3 normal{Vec3::Zero()};
  double radius = 0;
  bool plane = false;

  static Tangency sphere(const Vec3& c, double r) { return {c, Vec3::Zero(), r, false}; }
  static Tangency halfSpace(const Vec3& p, const Vec3& n) { return {p, n, 0.0, true}; }
};

struct SphereFit {
  Vec3 center;
  double radius;
};

/// Spheres of positive radius tangent to all four constraints (at least one a
/// sphere). Returns the number of solutions written to `out` (0, 1 or 2),
/// smallest radius first.
int tangentSphere4(const std::array<Tangency, 4>& c, std::array<SphereFit, 2>& out);

/// Centres of spheres of the given radius tangent to three constraints (at
/// least one a sphere). Returns the number of solutions (0, 1 or 2).
int tangentSphere3(const std::array<Tangency, 3>& c, double radius, std::array<Vec3, 2>& out);

}  // namespace demix
