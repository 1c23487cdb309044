// Zones of imposed motion: selection and the loading ramp.
#include <gtest/gtest.h>

#include <numbers>

#include "demix/core/error.hpp"
#include "demix/loading/zones.hpp"

using namespace demix;

namespace {
Particles column() {
  Assembly a;
  for (int k = 0; k < 10; ++k) a.add(Vec3(0.005, 0.005, 0.005 + 0.01 * k), 0.005, 1);
  return Particles::fromAssembly(a, 2400);
}
}  // namespace

TEST(Zones, FaceSlabSelectsByDepth) {
  Particles p = column();  // spans z in [0, 0.1]
  ZoneSpec s;
  s.name = "top";
  s.face = "zmax";
  s.thickness = 0.021;  // centres at depth 0.005 and 0.015 and none else
  Zone z = makeZone(s, p, nullptr);
  EXPECT_EQ(z.members, (std::vector<int>{8, 9}));
  EXPECT_NEAR(z.area, 0.01 * 0.01, 1e-15);
  s.face = "zmin";
  s.thickness = 0.006;
  EXPECT_EQ(makeZone(s, p, nullptr).members, (std::vector<int>{0}));
}

TEST(Zones, SeveralFacesMakeOneFrame) {
  // The column's top slab and its bottom slab, as one zone: an L- or
  // U-shaped rigid frame (Nooru-Mohamed's loading frames).
  Particles p = column();
  ZoneSpec s;
  s.name = "frame";
  s.face = "zmax+zmin";
  s.thickness = 0.011;
  Zone z = makeZone(s, p, nullptr);
  EXPECT_EQ(z.members, (std::vector<int>{0, 9}));
  EXPECT_NEAR(z.area, 0.01 * 0.01, 1e-15);  // the first face's section
}

TEST(Zones, ForceRisesOnItsOwnRamp) {
  ZoneSpec s;
  s.name = "frame";
  s.face = "zmax";
  s.thickness = 0.011;
  s.start = 1.5;     // the imposed components move late
  s.duration = 8.0;
  s.forceControlled = {true, false, false};
  s.force = Vec3(5e3, 0, 0);
  s.forceStart = 0;  // the force first
  s.forceDuration = 1.2;
  Zone z = makeZone(s, column(), nullptr);
  EXPECT_DOUBLE_EQ(z.forceProfile(1.2), 1.0);
  EXPECT_DOUBLE_EQ(z.profile(1.2), 0.0);
  EXPECT_GT(z.forceProfile(0.6), 0.0);
  s.forceStart = s.forceDuration = -1;  // not given: the zone's own ramp
  Zone same = makeZone(s, column(), nullptr);
  EXPECT_DOUBLE_EQ(same.forceProfile(1.2), 0.0);
  EXPECT_DOUBLE_EQ(same.forceProfile(9.5), 1.0);
}

TEST(Zones, EmptyZoneIsAnError) {
  Particles p = column();
  ZoneSpec s;
  s.name = "top";
  s.face = "zmax";
  s.thickness = 0.001;
  s.source = "scenario.toml";
  try {
    makeZone(s, p, nullptr);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("zone 'top' selects no DE"), std::string::npos) << e.what();
  }
}

TEST(Zones, RampStartsAndEndsAtRest) {
  Zone z;
  z.duration = 2.0;
  z.displacement = Vec3(0, 0, -1e-5);
  EXPECT_DOUBLE_EQ(z.profile(0), 0.0);
  EXPECT_DOUBLE_EQ(z.profile(1.0), 0.5);
  EXPECT_DOUBLE_EQ(z.profile(2.0), 1.0);
  EXPECT_DOUBLE_EQ(z.profile(5.0), 1.0);
  // Zero slope at both ends: s'(x) = 1 - cos(2 pi x).
  const double h = 1e-6;
  EXPECT_NEAR((z.profile(h) - z.profile(0)) / h, 0.0, 1e-5);
  EXPECT_NEAR((z.profile(2.0) - z.profile(2.0 - h)) / h, 0.0, 1e-5);
  // Velocity mode: v T/2 at the end of the ramp, then v per second.
  z.velocityMode = true;
  EXPECT_NEAR(z.profile(2.0), 1.0, 1e-15);
  EXPECT_NEAR(z.profile(3.0), 2.0, 1e-15);
}

TEST(Zones, AffineMotion) {
  Zone z;
  z.displacement = Vec3(1, 0, 0);
  z.gradient(0, 2) = 0.5;
  z.centre = Vec3(0, 0, 1);
  EXPECT_TRUE(z.motionOf(Vec3(0, 0, 3)).isApprox(Vec3(2, 0, 0)));
}

TEST(Zones, StartTimeDelaysTheRamp) {
  Zone z;
  z.duration = 1.0;
  z.start = 2.0;
  EXPECT_DOUBLE_EQ(z.profile(1.5), 0.0);
  EXPECT_DOUBLE_EQ(z.profile(2.5), 0.5);
  EXPECT_DOUBLE_EQ(z.forceProfile(3.5), 1.0);
}

TEST(Zones, BoxFilterKeepsPartOfAFace) {
  Particles p = column();
  ZoneSpec s;
  s.name = "upper half of the side";
  s.face = "xmin";
  s.thickness = 0.02;  // the whole column
  Box3 box;
  box.lo = Vec3(-1, -1, 0.05);
  box.hi = Vec3(1, 1, 1);
  s.within = box;
  EXPECT_EQ(makeZone(s, p, nullptr).members, (std::vector<int>{5, 6, 7, 8, 9}));
}
