#include "demix/model/spectral_step.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdint>

namespace demix {

void DeMotion::setZero() {
  for (Vec3& v : move) v.setZero();
  for (Vec3& v : turn) v.setZero();
}

namespace {

double dot(const DeMotion& a, const DeMotion& b) {
  double s = 0;
  for (std::size_t i = 0; i < a.size(); ++i) s += a.move[i].dot(b.move[i]) + a.turn[i].dot(b.turn[i]);
  return s;
}

// a += c b
void addScaled(DeMotion& a, double c, const DeMotion& b) {
  for (std::size_t i = 0; i < a.size(); ++i) a.move[i] += c * b.move[i], a.turn[i] += c * b.turn[i];
}

// In [-1, 1), from the index alone (SplitMix64): the same start on any build.
double pseudoRandom(std::uint64_t k) {
  std::uint64_t z = k + 0x9e3779b97f4a7c15ull;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  z ^= z >> 31;
  return double(z >> 11) * 0x1.0p-52 - 1.0;
}

// A Ritz value's small residual says an eigenvalue lies near it, not that
// none lies above: a few more iterations let an isolated top one show.
constexpr int kMinIterations = 20;

}  // namespace

SpectrumEstimate largestEigenvalue(const std::vector<double>& mass, const std::vector<double>& inertia,
                                   const StiffnessProduct& stiffness, int maxIterations, double tolerance) {
  const std::size_t n = mass.size();
  // y = M^1/2 u: the symmetric operator A y = M^-1/2 K M^-1/2 y.
  std::vector<double> moveScale(n, 0.0), turnScale(n, 0.0);  // M^-1/2, zero for a DE left out
  for (std::size_t i = 0; i < n; ++i) {
    if (mass[i] > 0) moveScale[i] = 1 / std::sqrt(mass[i]);
    if (mass[i] > 0 && inertia[i] > 0) turnScale[i] = 1 / std::sqrt(inertia[i]);
  }
  auto scale = [&](DeMotion& v) {
    for (std::size_t i = 0; i < n; ++i) v.move[i] *= moveScale[i], v.turn[i] *= turnScale[i];
  };
  DeMotion q(n), previous(n), w(n), u(n);
  for (std::size_t i = 0; i < n; ++i)
    for (int a = 0; a < 3; ++a) {
      q.move[i][a] = moveScale[i] > 0 ? pseudoRandom(6 * i + a) : 0.0;
      q.turn[i][a] = turnScale[i] > 0 ? pseudoRandom(6 * i + 3 + a) : 0.0;
    }
  const double start = std::sqrt(dot(q, q));
  SpectrumEstimate e;
  if (!(start > 0)) return e;
  for (std::size_t i = 0; i < n; ++i) q.move[i] /= start, q.turn[i] /= start;

  std::vector<double> alpha, beta;  // the tridiagonal T: diagonal and the subdiagonal
  double betaLast = 0;
  for (int j = 0; j < maxIterations; ++j) {
    u = q;
    scale(u);
    w.setZero();
    stiffness(u, w);
    scale(w);
    alpha.push_back(dot(w, q));
    addScaled(w, -alpha.back(), q);
    if (j > 0) addScaled(w, -betaLast, previous);
    betaLast = std::sqrt(dot(w, w));
    e.iterations = j + 1;

    const int m = int(alpha.size());
    Eigen::VectorXd d = Eigen::Map<const Eigen::VectorXd>(alpha.data(), m);
    Eigen::VectorXd sub = m > 1 ? Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(beta.data(), m - 1))
                                : Eigen::VectorXd(0);
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> t;
    t.computeFromTridiagonal(d, sub, Eigen::ComputeEigenvectors);
    const double theta = t.eigenvalues()(m - 1);
    const double r = betaLast * std::abs(t.eigenvectors()(m - 1, m - 1));  // |A x - theta x| of its Ritz vector
    e.omega2 = theta + r;
    e.residual = theta > 0 ? r / theta : 0.0;
    if (j + 1 >= kMinIterations && theta > 0 && r <= tolerance * theta) break;
    if (!(betaLast > 1e-14 * std::abs(theta))) break;  // an invariant subspace: theta is exact
    beta.push_back(betaLast);
    std::swap(previous, q);
    q = w;
    for (std::size_t i = 0; i < n; ++i) q.move[i] /= betaLast, q.turn[i] /= betaLast;
  }
  return e;
}

}  // namespace demix
