#include "demix/analysis/strain_fit.hpp"

#include <Eigen/LU>

#include "demix/core/error.hpp"

namespace demix {

StrainFit fitStrain(const Particles& p, const std::vector<char>& include) {
  auto use = [&](std::size_t i) { return include.empty() || include[i]; };
  Vec3 centre = Vec3::Zero();
  std::size_t n = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (use(i)) {
      centre += p.initialPosition[i];
      ++n;
    }
  if (n < 4) throw InputError("strain fit needs at least 4 DEs, got " + std::to_string(n));
  centre /= double(n);
  Eigen::Matrix3d xx = Eigen::Matrix3d::Zero(), ux = Eigen::Matrix3d::Zero();
  Vec3 ubar = Vec3::Zero();
  for (std::size_t i = 0; i < p.size(); ++i)
    if (use(i)) ubar += p.position[i] - p.initialPosition[i];
  ubar /= double(n);
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!use(i)) continue;
    const Vec3 x = p.initialPosition[i] - centre;
    const Vec3 u = p.position[i] - p.initialPosition[i] - ubar;
    xx += x * x.transpose();
    ux += u * x.transpose();
  }
  Eigen::FullPivLU<Eigen::Matrix3d> lu(xx);
  if (!lu.isInvertible()) throw InputError("strain fit: the DEs are coplanar");
  StrainFit f;
  f.gradient = ux * lu.inverse();
  f.strain = 0.5 * (f.gradient + f.gradient.transpose());
  f.used = n;
  return f;
}

}  // namespace demix
