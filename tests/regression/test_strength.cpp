// Identification of C0 for the seed's compressive strength, 33 MPa, on a
// small sample, then the check the issue asks for: the identified value
// reproduces sigma_c within 5 % in a test at another loading rate.
#include <gtest/gtest.h>

#include <numbers>

#include "demix/calibration/elastic_calibration.hpp"
#include "demix/calibration/strength_calibration.hpp"
#include "demix/mesh/gmsh_mesher.hpp"
#include "demix/packing/sphere_padder.hpp"

using namespace demix;

namespace {
struct StrengthCase {
  Assembly sample;
  MicroMacroParams elastic;
  LabTestSpec compression;
  DemControls controls;
};
const StrengthCase& setup() {
  static const StrengthCase s = [] {
    StrengthCase x;
    ShapeSpec box;
    box.size = {0.05, 0.05, 0.1};
    x.sample = padMesh(meshShape(box, 0.025), PaddingParams{});  // about 1,700 DEs
    ElasticTargets t;
    t.tolerance = 0.01;
    LabTestSpec elastic;
    elastic.transits = 10;
    x.elastic = calibrateElastic(x.sample, t, elastic, DemControls{}).params;
    x.compression.strain = -5e-3;
    x.compression.transits = 30;
    x.compression.stopAfterPeak = 0.7;
    const double deg = std::numbers::pi / 180;
    x.controls.fracture = ConcreteParams{6e6, 6e6, 15 * deg, 5};
    x.controls.contactFrictionAngle = 15 * deg;
    return x;
  }();
  return s;
}
}  // namespace

TEST(Strength, CohesionForThirtyThreeMegapascals) {
  const StrengthCase& s = setup();
  StrengthCalibration c = calibrateCohesion(s.sample, s.elastic, s.compression, s.controls, 33e6, 0.02, 10);
  ASSERT_TRUE(c.converged);
  EXPECT_NEAR(c.compressiveStrength, 33e6, 0.02 * 33e6);
  // Seed: "the identified C0 and xi reproduce sigma_c within 5 %" -- here at
  // a loading ramp 1.5 times slower.
  DemControls check = s.controls;
  check.fracture->cohesion = c.cohesion;
  LabTestSpec slower = s.compression;
  slower.transits = 45;
  LabTestResult r = runLabTest(s.sample, s.elastic, slower, check);
  EXPECT_NEAR(std::abs(r.peakStress), 33e6, 0.05 * 33e6);
  EXPECT_GT(r.brokenLinks, r.links / 20);  // it did fail
}

TEST(Strength, TensileSplittingCapsTheCompressiveStrength) {
  // With T = 2 MPa no C0 reaches 33 MPa: the calibration says so.
  StrengthCase s = setup();
  s.controls.fracture->tensileStrength = 2e6;
  StrengthCalibration c = calibrateCohesion(s.sample, s.elastic, s.compression, s.controls, 33e6, 0.02, 10);
  EXPECT_FALSE(c.converged);
  EXPECT_TRUE(c.saturated);
  EXPECT_LT(c.compressiveStrength, 33e6);
}
