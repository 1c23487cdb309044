#include "demix/geometry/tangent_sphere.hpp"

#include <Eigen/Dense>
#include <cmath>

namespace demix {

namespace {

// One linear equation a . x + m R = b of the unknown centre x and radius R,
// written relative to the reference sphere's centre (origin shifted to it).
struct Row {
  Vec3 a;
  double m, b;
};

// Sphere j minus reference sphere (centre at origin, radius r0):
// 2 c_j . x + 2 (r_j - r0) R = |c_j|^2 - r_j^2 + r0^2.
// Plane: n . x - R = n . p.
Row linearRow(const Tangency& t, const Vec3& origin, double r0) {
  if (t.plane) return {t.normal, -1.0, t.normal.dot(t.point - origin)};
  Vec3 c = t.point - origin;
  return {2.0 * c, 2.0 * (t.radius - r0), c.squaredNorm() - t.radius * t.radius + r0 * r0};
}

template <std::size_t N>
int referenceSphere(const std::array<Tangency, N>& c) {
  for (std::size_t i = 0; i < N; ++i)
    if (!c[i].plane) return int(i);
  return -1;
}

// Real roots of a t^2 + b t + c = 0 (stable form), ascending.
int quadraticRoots(double a, double b, double c, double& t0, double& t1) {
  double scale = std::max({std::abs(a), std::abs(b), std::abs(c)});
  if (scale == 0) return 0;
  if (std::abs(a) < 1e-14 * scale) {
    if (std::abs(b) < 1e-300) return 0;
    t0 = t1 = -c / b;
    return 1;
  }
  double disc = b * b - 4 * a * c;
  if (disc < 0) {
    if (disc < -1e-12 * b * b) return 0;
    disc = 0;
  }
  double q = -0.5 * (b + std::copysign(std::sqrt(disc), b));
  t0 = q / a;
  t1 = q != 0 ? c / q : t0;
  if (t0 > t1) std::swap(t0, t1);
  return 2;
}

}  // namespace

int tangentSphere4(const std::array<Tangency, 4>& c, std::array<SphereFit, 2>& out) {
  int ref = referenceSphere(c);
  if (ref < 0) return 0;
  const Vec3 origin = c[ref].point;
  const double r0 = c[ref].radius;
  Eigen::Matrix3d M;
  Vec3 m, b;
  int row = 0;
  for (int i = 0; i < 4; ++i) {
    if (i == ref) continue;
    Row r = linearRow(c[i], origin, r0);
    M.row(row) = r.a.transpose();
    m[row] = r.m;
    b[row] = r.b;
    ++row;
  }
  Eigen::FullPivLU<Eigen::Matrix3d> lu(M);
  if (!lu.isInvertible() || std::abs(lu.determinant()) < 1e-12 * std::pow(M.norm(), 3)) return 0;
  // x = p + R u; then |x|^2 = (R + r0)^2 fixes R.
  Vec3 p = lu.solve(b);
  Vec3 u = -lu.solve(m);
  double qa = u.squaredNorm() - 1.0;
  double qb = 2.0 * (p.dot(u) - r0);
  double qc = p.squaredNorm() - r0 * r0;
  double t[2];
  int n = quadraticRoots(qa, qb, qc, t[0], t[1]);
  int found = 0;
  for (int k = 0; k < n; ++k) {
    if (!(t[k] > 0) || (k == 1 && t[1] == t[0])) continue;
    out[found++] = {origin + p + t[k] * u, t[k]};
  }
  return found;
}

int tangentSphere3(const std::array<Tangency, 3>& c, double radius, std::array<Vec3, 2>& out) {
  int ref = referenceSphere(c);
  if (ref < 0) return 0;
  const Vec3 origin = c[ref].point;
  const double s0 = c[ref].radius + radius;
  // Two linear equations a_k . x = b_k (R known), then |x| = s0.
  Vec3 a[2];
  double b[2];
  int row = 0;
  for (int i = 0; i < 3; ++i) {
    if (i == ref) continue;
    Row r = linearRow(c[i], origin, c[ref].radius);
    a[row] = r.a;
    b[row] = r.b - r.m * radius;
    ++row;
  }
  Vec3 d = a[0].cross(a[1]);
  double dd = d.squaredNorm();
  if (dd < 1e-24 * a[0].squaredNorm() * a[1].squaredNorm()) return 0;
  // Point on the line closest to the origin: x0 = (b0 (a1 x d) + b1 (d x a0)) / |d|^2.
  Vec3 x0 = (b[0] * a[1].cross(d) + b[1] * d.cross(a[0])) / dd;
  double h2 = s0 * s0 - x0.squaredNorm();
  if (h2 < 0) return 0;
  Vec3 e = d / std::sqrt(dd);
  double h = std::sqrt(h2);
  out[0] = origin + x0 - h * e;
  out[1] = origin + x0 + h * e;
  return h > 0 ? 2 : 1;
}

}  // namespace demix
