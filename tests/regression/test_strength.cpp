// Identification of C0 for the seed's compressive strength, 33 MPa, on a
// small sample, then the check the issue asks for: the identified value
// reproduces sigma_c within 5 % in a test at another loading rate. And the
// identification of xi for a fracture energy, in tension to separation.
#include <gtest/gtest.h>

#include <numbers>

#include "demix/calibration/elastic_calibration.hpp"
#include "demix/calibration/strength_calibration.hpp"
#include "demix/core/error.hpp"
#include "demix/mesh/gmsh_mesher.hpp"
#include "demix/packing/sphere_padder.hpp"

using namespace demix;

namespace {
struct StrengthCase {
  Assembly sample;
  MicroMacroParams elastic;
  LabTestSpec compression, tension;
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
    // Ramps in P-wave transits of sqrt(E / rho): since the DEs weigh the
    // concrete's mass (docs/dem.md), 1.22 x the transits of the lighter DEs
    // before keep the same quasi-static pace (30 and 200 then).
    x.compression.transits = 37;
    x.compression.stopAfterPeak = 0.7;
    x.tension.strain = 2e-3;  // twice the calibrate command's speed and travel
    x.tension.transits = 245;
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
  slower.transits = 55;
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

TEST(Strength, FractureEnergyNeedsASeparatedSample) {
  LabTestResult r;
  r.peakStress = 3e6;
  r.meanStressAtEnd = 1e4;
  r.stress = 0.3e6;  // a half ringing at the last sample: the mean is what counts
  r.dissipated = 2.0;
  r.area = 0.01;
  EXPECT_DOUBLE_EQ(fractureEnergy(r), 200.0);
  r.meanStressAtEnd = 0.5e6;  // still carrying a sixth of the peak
  EXPECT_THROW(fractureEnergy(r), InputError);
}

TEST(Strength, FractureEnergyOfANotchedSample) {
  // (work - elastic - kinetic) / ligament, once the pulling zone is unloaded.
  ZoneRunResult r;
  r.zoneNames = {"bottom", "top"};
  r.reactions = {Vec3(0, -40, 0), Vec3(0, 30, 40)};  // |top| = 50 N
  r.peakReactions = {2e4, 2e4};
  r.energies.work = 5.0;
  r.energies.elastic = 0.5;
  r.energies.kinetic = 1.5;
  EXPECT_DOUBLE_EQ(fractureEnergy(r, "top", 0.02), 150.0);
  r.reactions[1] = Vec3(0, 3e3, 0);  // 15 % of the peak: still holding
  EXPECT_THROW(fractureEnergy(r, "top", 0.02), InputError);
  EXPECT_THROW(fractureEnergy(r, "middle", 0.02), InputError);
}

TEST(Strength, SofteningForAFractureEnergy) {
  const StrengthCase& s = setup();
  // G_f of a link that breaks is (1 + xi) S_int T^2 / (2 K_N): more softening
  // dissipates more, though less than in proportion, since links that break
  // away from the crack, or in shear, add a part that does not scale.
  auto measure = [&](double xi) {
    DemControls c = s.controls;
    c.fracture->softening = xi;
    return fractureEnergy(runLabTest(s.sample, s.elastic, s.tension, c));
  };
  const double g2 = measure(2), g8 = measure(8);
  EXPECT_GT(g8 / g2, 1.3);  // sample 3 of examples/09 gave 1.47 from xi = 1.84 to 5 (1 + xi: 2.11)
  EXPECT_LT(g8 / g2, 9.0 / 3.0);
  // Of the order of normal concrete's 60-150 J/m^2 (REFERENCE.md sec. 9):
  // a wrong area or energy would be off by orders of magnitude.
  EXPECT_GT(g2, 20);
  EXPECT_LT(g8, 500);
  const double target = 0.5 * (g2 + g8);
  SofteningCalibration c = calibrateSoftening(s.sample, s.elastic, s.tension, s.controls, target, 0.05, 10);
  ASSERT_TRUE(c.converged);
  EXPECT_NEAR(c.fractureEnergy, target, 0.05 * target);
  EXPECT_GT(c.softening, 2);
  EXPECT_LT(c.softening, 8);
  EXPECT_LE(c.history.size(), 4u);
}

TEST(Strength, TooSmallAFractureEnergyIsOutOfReach) {
  StrengthCase s = setup();
  s.controls.fracture->softening = kSmallestSoftening;  // one test is enough to tell
  SofteningCalibration c = calibrateSoftening(s.sample, s.elastic, s.tension, s.controls, 1.0, 0.05, 10);
  EXPECT_EQ(c.history.size(), 1u);
  EXPECT_FALSE(c.converged);
  EXPECT_TRUE(c.outOfReach);
  EXPECT_DOUBLE_EQ(c.softening, kSmallestSoftening);
}

TEST(Strength, TensileStrengthForADirectTensileStrength) {
  const StrengthCase& s = setup();
  LabTestSpec tension = s.tension;
  tension.stopAfterPeak = 0.7;  // the peak is all the stage reads
  // The peak is nearly proportional to T (C0 and xi held): sample 3 of
  // examples/09 gave 1.15 T at xi = 5.4 and 1.34 T at xi = 20.
  const double target = 3e6;
  DirectTensionCalibration c = calibrateDirectTension(s.sample, s.elastic, tension, s.controls, target, 0.03, 10);
  ASSERT_TRUE(c.converged);
  EXPECT_NEAR(c.directTensileStrength, target, 0.03 * target);
  EXPECT_LE(c.history.size(), 4u);  // a secant on log T of a near-proportional peak: 2 or 3 tests
  const DirectTensionStep& first = c.history.front();  // T = 6 MPa
  // About T (1.15-1.34 T on sample 3); within 10 % of proportional.
  EXPECT_GT(first.peakStress, 0.8 * first.tensileStrength);
  EXPECT_LT(first.peakStress, 1.6 * first.tensileStrength);
  EXPECT_NEAR(c.tensileStrength / target, first.tensileStrength / first.peakStress,
              0.1 * first.tensileStrength / first.peakStress);
  EXPECT_THROW(calibrateDirectTension(s.sample, s.elastic, s.compression, s.controls, target, 0.03, 10), InputError);
}
