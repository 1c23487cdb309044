#pragma once
// Point-in-tetrahedron, closest point on a triangle, sphere-sphere lens volume.
#include <array>

#include "demix/core/vec3.hpp"

namespace demix {

/// Barycentric coordinates of p in tet (a, b, c, d); all >= -tol means inside.
Eigen::Vector4d barycentric(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);
bool pointInTet(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d,
                double tol = 1e-12);

/// Closest point to p on triangle (a, b, c) (Voronoi-region walk).
Vec3 closestPointOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);
/// The same point as barycentric weights of (a, b, c) (Ericson, Real-Time
/// Collision Detection, 5.1.5), for spreading a contact force on the nodes.
std::array<double, 3> closestWeightsOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

/// Volume of the intersection of two spheres with centre distance d [m^3].
double lensVolume(double d, double r1, double r2);

}  // namespace demix
