// The elastic regime end to end on a small sample: identify alpha, beta,
// gamma for E = 30 GPa, nu = 0.2 (the seed's targets), then check them on
// other tests of the same sample. Tolerances are stated beside each check.
#include <gtest/gtest.h>

#include "demix/calibration/elastic_calibration.hpp"
#include "demix/mesh/gmsh_mesher.hpp"
#include "demix/packing/sphere_padder.hpp"

using namespace demix;

namespace {
const Assembly& sample() {
  static const Assembly a = [] {
    ShapeSpec cube;
    cube.size = {0.05, 0.05, 0.05};  // 3 tets per edge: about 2,100 DEs
    return padMesh(meshShape(cube, 0.05 / 3), PaddingParams{});
  }();
  return a;
}
}  // namespace

TEST(Elastic, CalibrationReachesTargetsAndHoldsInTensionAndShear) {
  ElasticTargets t;  // 30 GPa, 0.2, tolerance 0.5 %
  LabTestSpec compression;
  compression.strain = -1e-4;
  compression.transits = 10;
  DemControls c;
  ElasticCalibration cal = calibrateElastic(sample(), t, compression, c);
  ASSERT_TRUE(cal.converged);
  EXPECT_NEAR(cal.youngModulus, 30e9, 0.005 * 30e9);
  EXPECT_NEAR(cal.poissonRatio, 0.2, 0.005 * 0.2);
  // alpha, beta, gamma of the order reported for such packings (3-4, 2-3).
  EXPECT_GT(cal.params.alpha, 2);
  EXPECT_LT(cal.params.alpha, 5);

  // Linear elasticity: tension at twice the strain gives the same moduli
  // (1 % on E, 2 % on nu), quasi-statically (kinetic / elastic < 1e-3).
  LabTestSpec tension = compression;
  tension.strain = 2e-4;
  LabTestResult r = runLabTest(sample(), cal.params, tension, c);
  EXPECT_NEAR(r.youngModulus, 30e9, 0.01 * 30e9);
  EXPECT_NEAR(r.poissonRatio, 0.2, 0.02 * 0.2);
  EXPECT_LT(r.kineticToElastic, 1e-3);

  // Pure shear: G within 8 % of E / (2 (1 + nu)) = 12.5 GPa (the seed's
  // Table 2 reaches at most 7.8 % between observed and target G).
  LabTestSpec shear = compression;
  shear.kind = LabTestSpec::Kind::Shear;
  shear.strain = 1e-4;
  LabTestResult g = runLabTest(sample(), cal.params, shear, c);
  EXPECT_NEAR(g.shearModulus, 12.5e9, 0.08 * 12.5e9);
}
