// The steel-concrete bond laws of one link (coupling/bond_law.hpp) against
// hand calculations.
#include <gtest/gtest.h>

#include <cmath>

#include "demix/coupling/bond_law.hpp"
#include "support.hpp"

using namespace demix;

namespace {
// fck = 25 MPa (the seed's f_cm = 33 MPa), clear rib spacing 10 mm.
BondSlipEnvelope confinedGood() {
  return BondSlipEnvelope::modelCode2010(25e6, BondConfinement::Confined, BondCondition::Good, 10e-3);
}
}  // namespace

TEST(BondSlipEnvelope, ModelCode2010ConfinedGoodBond) {
  const BondSlipEnvelope e = confinedGood();
  EXPECT_DOUBLE_EQ(e.tauMax, 12.5e6);  // 2.5 sqrt(25)
  EXPECT_DOUBLE_EQ(e.tauF, 5.0e6);     // 0.4 tau_max
  EXPECT_DOUBLE_EQ(e(0.0), 0.0);
  EXPECT_NEAR(e(0.5e-3), 12.5e6 * std::pow(0.5, 0.4), 1e-6);  // 9.473 MPa on the rise
  EXPECT_DOUBLE_EQ(e(1.5e-3), 12.5e6);                         // plateau from s1 = 1 mm to s2 = 2 mm
  EXPECT_NEAR(e(6e-3), 12.5e6 - 7.5e6 * 4.0 / 8.0, 1e-6);      // halfway down to s3 = 10 mm: 8.75 MPa
  EXPECT_DOUBLE_EQ(e(20e-3), 5.0e6);                           // residual
  EXPECT_DOUBLE_EQ(e(-1.5e-3), e(1.5e-3));                     // either way along the bar
}

TEST(BondSlipEnvelope, UnconfinedAndOtherBondConditions) {
  const auto u = BondSlipEnvelope::modelCode2010(25e6, BondConfinement::Unconfined, BondCondition::Good, 10e-3);
  EXPECT_DOUBLE_EQ(u.tauMax, 10e6);
  EXPECT_DOUBLE_EQ(u.tauF, 1.5e6);
  EXPECT_DOUBLE_EQ(u(0.6e-3), 10e6);
  EXPECT_NEAR(u(0.8e-3), 10e6 - 8.5e6 * 0.5, 1e-6);
  const auto o = BondSlipEnvelope::modelCode2010(25e6, BondConfinement::Unconfined, BondCondition::Other, 10e-3);
  EXPECT_DOUBLE_EQ(o.tauMax, 5e6);
  EXPECT_DOUBLE_EQ(o.s3, 2.5e-3);
  auto msg = [](BondSlipEnvelope e) { return test_support::errorOf([&] { e.validate("bond.law"); }); };
  BondSlipEnvelope bad = confinedGood();
  bad.s3 = bad.s2;
  EXPECT_NE(msg(bad).find("0 < s1 <= s2 < s3"), std::string::npos);
  bad = confinedGood();
  bad.tauF = 2 * bad.tauMax;
  EXPECT_NE(msg(bad).find("tau_f"), std::string::npos);
  EXPECT_EQ(msg(confinedGood()), "(no error)");
}

TEST(BondSlipStress, MonotonicSlipFollowsTheEnvelope) {
  const BondSlipEnvelope e = confinedGood();
  BondSlipState st;
  for (double s = 0.05e-3; s < 12e-3; s += 0.05e-3) {
    const double tau = bondSlipStress(e, 1e15, s, st);  // stiff: every step reaches the envelope
    EXPECT_DOUBLE_EQ(tau, e(s)) << "at s = " << s;
  }
}

TEST(BondSlipStress, UnloadsAtTheInitialStiffnessAndReloadsToTheEnvelope) {
  const BondSlipEnvelope e = confinedGood();
  const double k = 1e12;  // [Pa/m]
  BondSlipState st;
  bondSlipStress(e, k, 0.25e-3, st);
  const double peak = bondSlipStress(e, k, 0.5e-3, st);
  EXPECT_DOUBLE_EQ(peak, e(0.5e-3));
  // 1 um back: the stress falls by k x 1 um = 1 MPa, not along the envelope.
  EXPECT_NEAR(bondSlipStress(e, k, 0.499e-3, st), peak - 1e6, 1e-3);
  // Forward again: elastic up to the envelope, which it follows once the slip grows past 0.5 mm.
  EXPECT_NEAR(bondSlipStress(e, k, 0.4995e-3, st), peak - 0.5e6, 1e-3);
  EXPECT_DOUBLE_EQ(bondSlipStress(e, k, 0.6e-3, st), e(0.6e-3));
}

TEST(BondSlipStress, SofteningIsKeptOnReloading) {
  // After a slip of 5 mm into the falling branch, reloading at 4.5 mm
  // reaches tau(5 mm), not the higher tau(4.5 mm): the bond is damaged.
  const BondSlipEnvelope e = confinedGood();
  BondSlipState st;
  for (double s = 0.1e-3; s <= 5e-3 + 1e-12; s += 0.1e-3) bondSlipStress(e, 1e15, s, st);
  EXPECT_NEAR(st.maxSlip, 5e-3, 1e-12);
  bondSlipStress(e, 1e15, 4e-3, st);  // back, sliding the other way
  EXPECT_DOUBLE_EQ(st.stress, -e(st.maxSlip));
  const double tau = bondSlipStress(e, 1e15, 4.5e-3, st);
  EXPECT_DOUBLE_EQ(tau, e(st.maxSlip));
  EXPECT_LT(tau, e(4.5e-3));
}

TEST(BondNormalForce, BrittleInTensionPlasticInCompression) {
  const double k = 1e9, ft = 1e3, fc = 5e3;  // [N/m], [N]
  BondNormalState st;
  EXPECT_DOUBLE_EQ(bondNormalForce(k, ft, fc, 5e-7, st), 500.0);
  EXPECT_DOUBLE_EQ(bondNormalForce(k, ft, fc, -1e-6, st), -1000.0);
  // Crushing at F_c, then elastic unloading from the permanent shortening.
  EXPECT_DOUBLE_EQ(bondNormalForce(k, ft, fc, -1e-5, st), -5e3);
  EXPECT_DOUBLE_EQ(st.plasticOffset, -5e-6);
  EXPECT_NEAR(bondNormalForce(k, ft, fc, -8e-6, st), -3e3, 1e-9);
  EXPECT_NEAR(bondNormalForce(k, ft, fc, -4.5e-6, st), 500, 1e-6);  // in tension below F_t: holds
  EXPECT_FALSE(st.broken);
  EXPECT_DOUBLE_EQ(bondNormalForce(k, ft, fc, -3e-6, st), 0.0);  // past F_t: broken
  EXPECT_TRUE(st.broken);
  EXPECT_DOUBLE_EQ(bondNormalForce(k, ft, fc, -2e-5, st), 0.0);  // for ever (contact takes over)
}
