#include "demix/fem/solid.hpp"

#include <algorithm>
#include <Eigen/SVD>

#include "demix/core/error.hpp"

namespace demix {

namespace {
Mat3 edges(const Vec3& x0, const Vec3& x1, const Vec3& x2, const Vec3& x3) {
  Mat3 d;
  d << x1 - x0, x2 - x0, x3 - x0;
  return d;
}
// Rotation of the polar decomposition (closest rotation to F), by SVD: it
// stays a rotation for crushed and inverted elements. (A closed-form
// eigen-decomposition of F^T F was faster but lost accuracy there, and the
// Brazilian strips gained energy.)
Mat3 polarRotation(const Mat3& F) {
  Eigen::JacobiSVD<Mat3> svd(F, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Mat3 U = svd.matrixU();
  const Mat3 V = svd.matrixV();
  if ((U * V.transpose()).determinant() < 0) U.col(2) *= -1;  // an inverted element: keep a rotation
  return U * V.transpose();
}
}  // namespace

void SolidElements::add(const std::array<int, 4>& t, const FeNodes& n, int mat, int prt, const std::string& where) {
  const auto& x = n.initialPosition;
  const Mat3 d = edges(x[t[0]], x[t[1]], x[t[2]], x[t[3]]);
  const double v = d.determinant() / 6;
  const double scale = std::pow((x[t[1]] - x[t[0]]).norm() + (x[t[2]] - x[t[0]]).norm() + (x[t[3]] - x[t[0]]).norm(), 3);
  if (!(v > 1e-12 * scale))
    throw InputError(where + ": element " + std::to_string(nodes.size()) + " has " +
                     (v < 0 ? "an inverted" : "a zero") + " volume (" + std::to_string(v) + " m^3)");
  nodes.push_back(t);
  volume0.push_back(v);
  inverseShape.push_back(d.inverse());
  material.push_back(mat);
  part.push_back(prt);
  state.emplace_back();
  plasticWork.push_back(0);
  stress.push_back(Mat3::Zero());
  nodeForce.push_back({Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero()});
}

void computeSolidForces(SolidElements& e, const FeNodes& n, const std::vector<FeMaterial>& materials) {
  const auto count = std::ptrdiff_t(e.size());
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t k = 0; k < count; ++k) {
    const auto& t = e.nodes[k];
    const auto& x = n.position;
    const Mat3 F = edges(x[t[0]], x[t[1]], x[t[2]], x[t[3]]) * e.inverseShape[k];
    const Mat3 R = polarRotation(F);
    const Mat3 RtF = R.transpose() * F;
    const Mat3 strain = 0.5 * (RtF + RtF.transpose()) - Mat3::Identity();
    const FeMaterial& m = materials[e.material[k]];
    const Mat3 flowBefore = e.state[k].plasticStrain;
    const Mat3 sigma = j2Stress(m, strain, e.state[k]);
    if (m.plastic()) e.plasticWork[k] += e.volume0[k] * sigma.cwiseProduct(e.state[k].plasticStrain - flowBefore).sum();
    e.stress[k] = R * sigma * R.transpose();
    // Internal forces on corners 1-3: V0 P Dm^-T, corner 0 balances them.
    const Mat3 H = e.volume0[k] * (R * sigma) * e.inverseShape[k].transpose();
    auto& f = e.nodeForce[k];
    f[1] = H.col(0);
    f[2] = H.col(1);
    f[3] = H.col(2);
    f[0] = -(f[1] + f[2] + f[3]);
  }
}

double tetCriticalStep(const std::array<Vec3, 4>& x, const FeMaterial& m) {
  const double v = std::abs(edges(x[0], x[1], x[2], x[3]).determinant()) / 6;
  static constexpr int face[4][3] = {{1, 2, 3}, {0, 2, 3}, {0, 1, 3}, {0, 1, 2}};
  double largest = 0;
  for (const auto& f : face) largest = std::max(largest, 0.5 * (x[f[1]] - x[f[0]]).cross(x[f[2]] - x[f[0]]).norm());
  return 3 * v / largest / m.dilatationalSpeed();
}

double vonMises(const Mat3& s) {
  const Mat3 dev = s - s.trace() / 3 * Mat3::Identity();
  return std::sqrt(1.5 * dev.squaredNorm());
}

}  // namespace demix
