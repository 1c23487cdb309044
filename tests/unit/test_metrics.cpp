// Packing metrics on assemblies whose answer is known by hand.
#include <gtest/gtest.h>

#include <numbers>

#include "demix/mesh/gmsh_mesher.hpp"
#include "demix/packing/metrics.hpp"

using namespace demix;

namespace {
// n x n x n simple cubic lattice, spacing 1, radius 0.5 (touching).
Assembly cubicLattice(int n) {
  Assembly a;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) a.add(Vec3(i, j, k), 0.5, 1);
  return a;
}
}  // namespace

TEST(Metrics, CubicLatticeCoordinationAndRosettes) {
  const int n = 6;
  Assembly a = cubicLattice(n);
  MetricsOptions o;
  o.interactionRange = 1.2;  // nearest neighbours only (next ones at sqrt 2)
  PackingMetrics m = computeMetrics(a, nullptr, o);
  const double pairs = 3.0 * n * n * (n - 1);
  EXPECT_EQ(m.count, std::size_t(n * n * n));
  EXPECT_EQ(m.links, std::size_t(pairs));
  EXPECT_DOUBLE_EQ(m.coordination, 2 * pairs / (n * n * n));  // 6 (n - 1) / n
  EXPECT_DOUBLE_EQ(m.contactCoordination, m.coordination);
  EXPECT_NEAR(m.maxOverlap, 0.0, 1e-15);
  // XY plane: x-links in the 0 deg bin, y-links in the 90 deg bin, z-links unseen.
  const Rosette& xy = m.rosettes[0];
  EXPECT_EQ(xy.plane, "XY");
  EXPECT_EQ(xy.projected, std::size_t(2 * n * n * (n - 1)));
  EXPECT_EQ(xy.binCount[0], n * n * (n - 1));
  EXPECT_EQ(xy.binCount[9], n * n * (n - 1));
  EXPECT_NEAR(xy.anisotropy, 0.0, 1e-12);  // second-order isotropic, but...
  EXPECT_GT(xy.binVariation, 2.0);          // ...far from a uniform rosette
  for (double e : m.fabricEigen) EXPECT_NEAR(e, 1.0 / 3.0, 1e-12);
  // With range 1.5 the face diagonals join: 6 n (n - 1)^2 more pairs.
  o.interactionRange = 1.5;
  EXPECT_EQ(computeMetrics(a, nullptr, o).links, std::size_t(pairs + 6.0 * n * (n - 1) * (n - 1)));
}

TEST(Metrics, ChainIsFullyAnisotropic) {
  Assembly a;
  for (int i = 0; i < 10; ++i) a.add(Vec3(i, 0, 0), 0.5, 0);
  PackingMetrics m = computeMetrics(a, nullptr, {});
  EXPECT_NEAR(m.rosettes[0].anisotropy, 1.0, 1e-12);  // XY
  EXPECT_EQ(m.rosettes[1].projected, 0u);             // YZ sees nothing
  EXPECT_NEAR(m.rosettes[2].anisotropy, 1.0, 1e-12);  // XZ
  EXPECT_NEAR(m.coordination, 2.0 * 9 / 10, 1e-15);
}

TEST(Metrics, UniformPlanarDirectionsGiveAFlatRosette) {
  std::vector<Vec3> dirs;
  for (int k = 0; k < 180; ++k) {
    double t = (k + 0.5) * std::numbers::pi / 180;
    dirs.emplace_back(std::cos(t), std::sin(t), 0);
  }
  Rosette r = rosetteOf(dirs, 0, 18);
  for (double c : r.binCount) EXPECT_EQ(c, 10);
  EXPECT_NEAR(r.anisotropy, 0.0, 1e-12);
  EXPECT_NEAR(r.binVariation, 0.0, 1e-12);
}

TEST(Metrics, LatticeSolidFractionAndHistogram) {
  const int n = 24;
  Assembly a = cubicLattice(n);
  ShapeSpec box;
  box.size = Vec3::Constant(n);
  TetMesh mesh = meshShape(box, n / 3.0);
  for (auto& p : mesh.nodes) p -= Vec3::Constant(0.5);  // cube [-0.5, n - 0.5]^3 holds the lattice
  PackingMetrics m = computeMetrics(a, &mesh, {});
  EXPECT_NEAR(m.solidFraction, std::numbers::pi / 6, 1e-9);
  ASSERT_GT(m.probeRadius, 0);
  EXPECT_NEAR(m.probeSolidFraction, std::numbers::pi / 6, 0.03 * std::numbers::pi / 6);
  std::size_t total = 0;
  for (auto c : m.histogram) total += c;
  EXPECT_EQ(total, a.size());
}
