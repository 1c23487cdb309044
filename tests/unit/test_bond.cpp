// The steel-concrete bond laws of one link (coupling/bond_law.hpp) against
// hand calculations.
#include <gtest/gtest.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkNew.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridReader.h>

#include <cmath>

#include <omp.h>

#include <filesystem>
#include <random>

#include "demix/analysis/bar_gauges.hpp"
#include "demix/calibration/bond_calibration.hpp"
#include "demix/coupling/bond_law.hpp"
#include "demix/coupling/bond_links.hpp"
#include "demix/fem/fe_model.hpp"
#include "demix/io/checkpoint.hpp"
#include "demix/io/vtk_series.hpp"
#include "demix/model/model.hpp"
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
  bad.s3 = 0.5 * bad.s2;
  EXPECT_NE(msg(bad).find("0 < s1 <= s2 <= s3"), std::string::npos);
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

TEST(BondSlipStress, SmoothBarSlidesAtItsFrictionBothWays) {
  // MC2010, plain bar, good bond, fck = 25 MPa: tau_max = tau_f = 0.5 MPa
  // from s1 = 0.01 mm (alpha = 0.5). Fig. 20's path on it, with k = 1e11
  // Pa/m: out to 0.05 mm, back to -0.05 mm, out again to 0.1 mm.
  const BondSlipEnvelope e = BondSlipEnvelope::modelCode2010Smooth(25e6, BondCondition::Good);
  EXPECT_DOUBLE_EQ(e.tauMax, 0.5e6);
  EXPECT_DOUBLE_EQ(e.tauF, 0.5e6);
  EXPECT_NEAR(e(0.005e-3), 0.5e6 * std::sqrt(0.5), 1e-6);
  EXPECT_DOUBLE_EQ(e(3e-3), 0.5e6);
  EXPECT_DOUBLE_EQ(BondSlipEnvelope::modelCode2010Smooth(25e6, BondCondition::Other).tauMax, 0.25e6);
  e.validate("smooth");  // s1 = s2 = s3 is a valid shape
  const double k = 1e11;
  BondSlipState st;
  for (double s = 0; s <= 0.05e-3 + 1e-15; s += 0.001e-3) bondSlipStress(e, k, s, st);
  EXPECT_DOUBLE_EQ(st.stress, 0.5e6);
  // Back by 5 um: elastic, 0.5 MPa less; by 10 um it has reversed to -tau_f.
  EXPECT_NEAR(bondSlipStress(e, k, 0.045e-3, st), 0.0, 1e-6);
  EXPECT_NEAR(bondSlipStress(e, k, 0.040e-3, st), -0.5e6, 1e-3);
  for (double s = 0.04e-3; s >= -0.05e-3 - 1e-15; s -= 0.001e-3) bondSlipStress(e, k, s, st);
  EXPECT_NEAR(st.stress, -0.5e6, 1e-3);  // friction, as strong the other way
  for (double s = -0.05e-3; s <= 0.1e-3 + 1e-15; s += 0.001e-3) bondSlipStress(e, k, s, st);
  EXPECT_NEAR(st.stress, 0.5e6, 1e-3);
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

namespace {

BondParams bondParams() {
  BondParams b;
  b.interactionFactor = 3.0;
  b.envelope = confinedGood();
  b.slipStiffness = 1e13;      // [Pa/m]: tau_max over 1.25 um
  b.normalStiffness = 1e13;
  b.tensileStrength = 3e6;
  b.compressiveStrength = 30e6;
  return b;
}

// A 12 mm bar along `points` (elements of 10 mm), and DEs at `centres`.
struct BarAndSpheres {
  FeModel fe;
  Particles p;
  BarAndSpheres(const std::vector<Vec3>& points, const std::vector<Vec3>& centres, double r = 4e-3) {
    FeMaterial steel;
    steel.density = 7800;
    steel.young = 210e9;
    steel.poisson = 0.3;
    fe.addBar("rebar", points, 12e-3, 10e-3, fe.addMaterial(steel, "test"));
    Assembly a;
    for (const Vec3& c : centres) a.add(c, r, 1);
    p = Particles::fromAssembly(a, 2400);
  }
};

}  // namespace

TEST(BondLinks, OneLinkPerDeWithinReachNoneBeyondTheEnds) {
  // Bar from x = 0 to 0.1 m; D_int = 3 x 6 mm = 18 mm.
  BarAndSpheres s({Vec3(0, 0, 0), Vec3(0.1, 0, 0)},
                  {Vec3(0.05, 0.010, 0), Vec3(0.03, 0, 0.017), Vec3(0.05, 0.019, 0), Vec3(-0.002, 0.01, 0),
                   Vec3(0.1, -0.01, 0), Vec3(0.102, 0.005, 0)});
  const BondLinks b = createBondLinks(s.fe, s.p, bondParams());
  ASSERT_EQ(b.size(), 3u);  // not the one 19 mm away, nor those beyond the two ends
  EXPECT_EQ(b.de, (std::vector<int>{0, 1, 4}));
  EXPECT_NEAR(b.restDistance[0], 0.010, 1e-15);
  // Over the node at 50 mm it projects onto two elements: one link, to the first.
  EXPECT_EQ(b.homeElement[0], 4);
  EXPECT_NEAR(b.homeParameter[0], 1.0, 1e-12);
  // Links on elements 2 (DE 1), 4 (DE 0) and 9 (DE 4). Each element's
  // surface pi d L goes to its links, and that of an element without one to
  // the nearest element with links, the earlier of two: 3 to 2; 5, 6 to 4;
  // 7, 8 to 9. The links stand for the surface from element 2 to 9.
  const double element = std::numbers::pi * 12e-3 * 10e-3;
  EXPECT_EQ(b.homeElement[1], 2);
  EXPECT_EQ(b.homeElement[2], 9);
  EXPECT_NEAR(b.area[1], 2 * element, 1e-15);
  EXPECT_NEAR(b.area[0], 3 * element, 1e-15);
  EXPECT_NEAR(b.area[2], 3 * element, 1e-15);
}

TEST(BondLinks, ADeInTheWedgeOfABendIsLinkedToTheJoint) {
  // An L-shaped bar: along x to (0.05, 0, 0), then along y. A DE outside the
  // bend projects onto neither leg; one inside it onto both: each gets one link.
  BarAndSpheres s({Vec3(0, 0, 0), Vec3(0.05, 0, 0), Vec3(0.05, 0.05, 0)},
                  {Vec3(0.058, -0.008, 0), Vec3(0.045, 0.005, 0)});
  const BondLinks b = createBondLinks(s.fe, s.p, bondParams());
  ASSERT_EQ(b.size(), 2u);
  EXPECT_EQ(b.de, (std::vector<int>{0, 1}));
  const auto& joint = s.fe.nodes.position[s.fe.beams.nodes[b.homeElement[0]][b.homeParameter[0] > 0.5 ? 1 : 0]];
  EXPECT_NEAR((joint - Vec3(0.05, 0, 0)).norm(), 0.0, 1e-15);
  EXPECT_NEAR(b.restDistance[0], std::sqrt(2.0) * 0.008, 1e-12);
}

TEST(BondLinks, ForcesAndMomentsBalanceForRandomGeometries) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 50; ++trial) {
    const Vec3 c(0.05 + 0.04 * u(rng), 0.012 * u(rng), 0.012 * u(rng));
    BarAndSpheres s({Vec3(0, 0, 0), Vec3(0.1, 0, 0)}, {c});
    BondLinks b = createBondLinks(s.fe, s.p, bondParams());
    ASSERT_EQ(b.size(), 1u);
    // Move the DE and the bar's nodes at random (slip, opening, bending of the bar).
    s.p.position[0] += Vec3(2e-3 * u(rng), 1e-5 * u(rng), 1e-5 * u(rng));
    for (auto& x : s.fe.nodes.position) x += Vec3(1e-5 * u(rng), 1e-4 * u(rng), 1e-4 * u(rng));
    for (auto& f : s.fe.nodes.force) f.setZero();
    computeBondForces(b, s.p, s.fe);
    Vec3 force = b.forceOnDe[0], moment = s.p.position[0].cross(b.forceOnDe[0]);
    for (std::size_t i = 0; i < s.fe.nodes.size(); ++i) {
      force += s.fe.nodes.force[i];
      moment += s.fe.nodes.position[i].cross(s.fe.nodes.force[i]);
    }
    const double scale = b.forceOnDe[0].norm();
    ASSERT_GT(scale, 0.0);
    EXPECT_LT(force.norm(), 1e-12 * scale) << trial;
    EXPECT_LT(moment.norm(), 1e-12 * scale * 0.1) << trial;  // lever arms of 0.1 m at most
  }
}

TEST(BondLinks, ARigidMotionOfBarAndDesGivesNoForce) {
  BarAndSpheres s({Vec3(0, 0, 0), Vec3(0.1, 0, 0)}, {Vec3(0.033, 0.009, 0.004), Vec3(0.071, -0.006, 0.008)});
  BondLinks b = createBondLinks(s.fe, s.p, bondParams());
  ASSERT_EQ(b.size(), 2u);
  const Mat3 R = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  const Vec3 shift(0.3, -0.2, 0.5);
  for (auto& x : s.p.position) x = R * x + shift;
  for (auto& x : s.fe.nodes.position) x = R * x + shift;
  computeBondForces(b, s.p, s.fe);
  for (std::size_t k = 0; k < b.size(); ++k) {
    EXPECT_LT(b.forceOnDe[k].norm(), 1e-6) << k;  // [N]: round-off of a 10 mm lever against 1e13 Pa/m x 1 cm^2
    EXPECT_NEAR(b.slipNow[k], 0.0, 1e-15);
  }
}

TEST(BondLinks, ASlipAlongTheBarGivesTheBondStressOfTheLaw) {
  // The DE slides 0.5 mm along the bar, past the node at 50 mm: P_N moves to
  // the next element, u_S = 0.5 mm, and the force is tau(0.5 mm) A back along the bar.
  BarAndSpheres s({Vec3(0, 0, 0), Vec3(0.1, 0, 0)}, {Vec3(0.0498, 0.008, 0)});
  const BondParams q = bondParams();
  BondLinks b = createBondLinks(s.fe, s.p, q);
  ASSERT_EQ(b.size(), 1u);
  EXPECT_EQ(b.homeElement[0], 4);
  for (int step = 1; step <= 50; ++step) {  // in steps of 10 um, as a pull-out would go
    s.p.position[0].x() = 0.0498 + step * 1e-5;
    computeBondForces(b, s.p, s.fe);
  }
  EXPECT_EQ(b.element[0], 5);
  EXPECT_NEAR(b.slipNow[0], 0.5e-3, 1e-12);
  EXPECT_NEAR(b.forceOnDe[0].x(), -q.envelope(0.5e-3) * b.area[0], 1e-6 * q.envelope(0.5e-3) * b.area[0]);
  EXPECT_NEAR(b.forceOnDe[0].y(), 0.0, 1e-9);
}

TEST(BondLinks, ALinkBrokenInTensionKeepsItsShearUntilItsDeLeaves) {
  // The DE slides 0.5 mm along the bar (a bond stress tau(0.5 mm)), then
  // is pulled away 1 um, past F_t = 3 MPa A over K_N = 1e13 Pa/m (0.3 um):
  // the normal spring breaks, the shear spring stays (the seed's two
  // independent laws). Moved beyond D_int = 3 x 6 mm of the axis, the DE
  // has left the bar: no force is left, even as it slides on, and what the
  // shear spring held is dissipated (the work done, nothing stored).
  BarAndSpheres s({Vec3(0, 0, 0), Vec3(0.1, 0, 0)}, {Vec3(0.0498, 0.008, 0)});
  const BondParams q = bondParams();
  BondLinks b = createBondLinks(s.fe, s.p, q);
  ASSERT_EQ(b.size(), 1u);
  for (int step = 1; step <= 50; ++step) {
    s.p.position[0].x() = 0.0498 + step * 1e-5;
    computeBondForces(b, s.p, s.fe);
  }
  const double fs = q.envelope(0.5e-3) * b.area[0];
  s.p.position[0].y() += 1e-6;
  computeBondForces(b, s.p, s.fe);
  EXPECT_TRUE(b.normal[0].broken);
  EXPECT_NEAR(b.forceOnDe[0].x(), -fs, 1e-6 * fs);
  const double held = 0.5 * fs * fs / (q.slipStiffness * b.area[0]);
  EXPECT_NEAR(bondEnergy(b), held, 1e-6 * held);
  const double workBefore = bondDissipation(b) + bondEnergy(b);
  s.p.position[0].y() = 0.0181;  // D_int = 18 mm
  computeBondForces(b, s.p, s.fe);
  EXPECT_EQ(b.forceOnDe[0], Vec3::Zero());
  EXPECT_EQ(bondEnergy(b), 0.0);
  for (int step = 51; step <= 60; ++step) {
    s.p.position[0] = Vec3(0.0498 + step * 1e-5, step % 2 ? 0.01 : 0.02, 0);  // back within D_int too: gone for good
    computeBondForces(b, s.p, s.fe);
    EXPECT_EQ(b.forceOnDe[0], Vec3::Zero());
    EXPECT_EQ(b.nodeForce[0][0], Vec3::Zero());
  }
  EXPECT_NEAR(bondDissipation(b), workBefore, 1e-9 * workBefore);
}

namespace {
// A 0.1 m bar through a block of DEs 8 mm apart, its ends pulled apart:
// the bond is the only thing holding the bar to the concrete.
Model bondedBlock() {
  std::vector<Vec3> centres;
  for (int i = 0; i < 12; ++i)
    for (int j = -2; j <= 2; ++j)
      for (int k = -2; k <= 2; ++k)
        if (j || k) centres.push_back(Vec3(0.006 + 0.008 * i, 0.008 * j, 0.008 * k));
  BarAndSpheres s({Vec3(0, 0, 0), Vec3(0.1, 0, 0)}, centres);
  CohesiveLinks links = createLinks(s.p, 1.2, {30e9, 0.2, 4.0, 1.0, 1.0});
  Model m(std::move(s.p), std::move(links), {});
  NodeDrive pull;
  pull.name = "pull";
  pull.nodes = {int(s.fe.nodes.size()) - 1};
  pull.velocity = Vec3(0.5, 0, 0);
  pull.ramp = 1e-5;
  s.fe.drives.push_back(pull);
  m.attachFem(std::move(s.fe), {30e9, 0.2, 4.0, 1.0, 1.0}, 0.0);
  m.attachBond({bondParams()});
  m.decideTimeStep(0, 0.5);
  return m;
}
}  // namespace

TEST(BondLinks, InAModelTheyPullTheConcreteAndRestartBitForBit) {
  const auto dir = std::filesystem::temp_directory_path() / "demix_bond_checkpoint";
  std::filesystem::create_directories(dir);
  using test_support::modelArchive;
  auto runWith = [&](int threads) {
    omp_set_num_threads(threads);
    Model a = bondedBlock();
    a.run(400);
    writeCheckpoint(dir / "bond.h5", {"test", "bond", "", "", a.steps(), a.time()}, modelArchive(a));
    a.run(400);
    Model b = bondedBlock();
    readCheckpoint(dir / "bond.h5", modelArchive(b));
    b.run(400);
    EXPECT_EQ(a.particles().position, b.particles().position);
    EXPECT_EQ(a.fem()->nodes.position, b.fem()->nodes.position);
    return a.particles().position;
  };
  const auto one = runWith(1), two = runWith(2);
  omp_set_num_threads(omp_get_num_procs());
  EXPECT_EQ(one, two);
  Model m = bondedBlock();
  m.run(800);
  // The bar's pull reaches the concrete through the links: the block moves along it.
  double mean = 0;
  for (std::size_t i = 0; i < m.particles().size(); ++i) mean += m.particles().position[i].x() - m.particles().initialPosition[i].x();
  EXPECT_GT(mean / double(m.particles().size()), 0.0);
  EXPECT_GT(m.energies().elastic, 0.0);
  std::filesystem::remove_all(dir);
}

TEST(CrackGauge, FindsTheBlocksThatMoveApartWithTheirOpenings) {
  // A bar along x over 0..0.3 m, and a row of DEs every 5 mm around it, at
  // two distances; slices of 10 mm. Three blocks: [0, 0.1), [0.1, 0.18)
  // moved by 0.2 mm, [0.2, 0.3] by 0.5 mm, with a crack that branches: the
  // slices [0.18, 0.2) moved by 0.35 mm. Cracks at 0.1 m (0.2 mm open) and
  // 0.19 m (0.3 mm, one crack). The face layer [0, 0.01), dragged by 1 mm,
  // is no crack, nor is a jump under 0.05 mm at 0.25 m. A DE past the
  // bar's end and one out of reach are not gauged.
  std::vector<Vec3> centres;
  for (int k = 0; k < 60; ++k) {
    centres.emplace_back(0.0025 + 0.005 * k, 0.02, 0);
    centres.emplace_back(0.0025 + 0.005 * k, 0, -0.03);
  }
  centres.emplace_back(0.31, 0.02, 0);  // beyond the end
  centres.emplace_back(0.15, 0.2, 0);   // out of reach
  BarAndSpheres s({Vec3(0, 0, 0), Vec3(0.3, 0, 0)}, centres, 2.5e-3);
  const CrackGauge gauge(s.fe, 0, s.p, 0.1, 0.01, 0.03, 5e-5);
  EXPECT_TRUE(gauge.cracks(s.p).empty());  // nothing has moved
  for (std::size_t i = 0; i < s.p.size(); ++i) {
    const double x = s.p.initialPosition[i].x();
    const double shift = i >= 120  ? 5e-3
                         : x < 0.01 ? -1e-3
                         : x >= 0.25 ? 0.54e-3
                         : x >= 0.2  ? 0.5e-3
                         : x >= 0.18 ? 0.35e-3
                         : x >= 0.1  ? 0.2e-3
                                     : 0.0;
    s.p.position[i].x() += shift + 1e-4 * x;  // and an elastic strain of 1e-4: no crack
  }
  const auto cracks = gauge.cracks(s.p);
  ASSERT_EQ(cracks.size(), 2u);
  EXPECT_NEAR(cracks[0].position, 0.1, 1e-9);
  EXPECT_NEAR(cracks[0].width, 0.2e-3 + 1e-4 * 0.01, 1e-12);
  EXPECT_NEAR(cracks[1].position, 0.19, 1e-9);
  EXPECT_NEAR(cracks[1].width, 0.3e-3 + 2e-4 * 0.01, 1e-12);  // two jumps, each with its elastic part
  const CrackSpacing sp = crackSpacing(cracks);
  EXPECT_NEAR(sp.mean, 0.09, 1e-9);
  EXPECT_NEAR(sp.max, 0.09, 1e-9);
}

TEST(BarProfile, StressAlongTheBarAndTheSlipOfItsLinks) {
  BarAndSpheres s({Vec3(0, 0, 0), Vec3(0.03, 0, 0)}, {Vec3(0.005, 0.01, 0), Vec3(0.025, 0.01, 0)});
  BondLinks b = createBondLinks(s.fe, s.p, bondParams());
  ASSERT_EQ(b.size(), 2u);
  b.slipNow = {1e-4, -2e-4};
  b.slip[0].stress = 2e6, b.slip[1].stress = -4e6;
  s.fe.beams.axialForce = {1000, 2000, 3000};
  const auto rows = barProfile(s.fe, b, 0);
  ASSERT_EQ(rows.size(), 3u);
  const double area = std::numbers::pi * 36e-6;
  EXPECT_NEAR(rows[1].position, 0.015, 1e-12);
  EXPECT_NEAR(rows[2].stress, 3000 / area, 1e-6);
  EXPECT_EQ(rows[0].links, 1);
  EXPECT_EQ(rows[1].links, 0);
  EXPECT_DOUBLE_EQ(rows[2].slip, -2e-4);
  // Weighted by surface: the first link also stands for element 1's.
  EXPECT_NEAR(meanBondStress(b, 0), (2 * 2e6 + 4e6) / 3, 1e-6);
  EXPECT_EQ(bondedBars(b), std::vector<int>{0});
}

TEST(PullOutCurve, ErrorIsTheRmsOfTheBondStressMissOverTauMax) {
  const BondSlipEnvelope law = confinedGood();  // s3 = 10 mm
  BondSlipCurve exact, low, shifted;
  for (int k = 0; k <= 4000; ++k) {
    const double s = 12e-3 * k / 4000;
    exact.slip.push_back(s), exact.stress.push_back(law(s));
    low.slip.push_back(s), low.stress.push_back(0.9 * law(s));
    shifted.slip.push_back(s), shifted.stress.push_back(law(s) + 0.05 * law.tauMax);
  }
  EXPECT_LT(curveError(exact, law), 2e-3);  // interpolation only, on the power rise
  EXPECT_NEAR(curveError(shifted, law), 0.05, 1e-3);
  // 0.1 tau(s) / tau_max in RMS over (0, s3], by hand on the same 200 slips.
  double sum = 0;
  for (int k = 1; k <= 200; ++k) sum += std::pow(0.1 * law(law.s3 * k / 200) / law.tauMax, 2);
  EXPECT_NEAR(curveError(low, law), std::sqrt(sum / 200), 2e-3);
  EXPECT_NEAR(exact.peakStress(), law.tauMax, 1e-6);
  EXPECT_GE(exact.slipAtPeak(), law.s1);
  // Points of no new slip are skipped; a test that stops short of s3 is refused.
  BondSlipCurve back = exact;
  back.slip.insert(back.slip.begin() + 10, 0.0), back.stress.insert(back.stress.begin() + 10, 0.0);
  EXPECT_NEAR(curveError(back, law), curveError(exact, law), 1e-12);
  BondSlipCurve shortCurve;
  shortCurve.slip = {0, 1e-3, 5e-3};
  shortCurve.stress = {0, 1e7, 1e7};
  EXPECT_NE(test_support::errorOf([&] { curveError(shortCurve, law); }).find("short of s3 = 10 mm"), std::string::npos);
}

TEST(BondVtu, LinksAreLinesFromTheDeToTheBarWithTheirState) {
  BarAndSpheres s({Vec3(0, 0, 0), Vec3(0.03, 0, 0)}, {Vec3(0.005, 0.01, 0), Vec3(0.025, 0, 0.012)});
  BondLinks b = createBondLinks(s.fe, s.p, bondParams());
  b.slipNow = {1e-4, -2e-4};
  b.slip[1].stress = -4e6, b.slip[1].maxSlip = 2e-4;
  b.normal[0].broken = true;
  b.released[0] = 1;
  const auto file = std::filesystem::temp_directory_path() / "demix_bond_links.vtu";
  writeBondVtu(s.p, s.fe, b, file.string());
  vtkNew<vtkXMLUnstructuredGridReader> r;
  r->SetFileName(file.string().c_str());
  r->Update();
  vtkUnstructuredGrid* g = r->GetOutput();
  ASSERT_EQ(g->GetNumberOfCells(), 2);
  ASSERT_EQ(g->GetNumberOfPoints(), 4);
  double p[3];
  g->GetPoint(1, p);  // P_N of the first link, on the bar under its DE
  EXPECT_NEAR(p[0], 0.005, 1e-12);
  EXPECT_NEAR(p[1], 0.0, 1e-12);
  for (const char* name : {"bar", "opening", "slip", "normal_force", "tangential_force", "bond_stress", "max_slip",
                           "normal_broken", "released"})
    ASSERT_NE(g->GetCellData()->GetArray(name), nullptr) << name;
  EXPECT_DOUBLE_EQ(g->GetCellData()->GetArray("slip")->GetTuple1(1), -2e-4);
  EXPECT_DOUBLE_EQ(g->GetCellData()->GetArray("bond_stress")->GetTuple1(1), -4e6);
  EXPECT_DOUBLE_EQ(g->GetCellData()->GetArray("tangential_force")->GetTuple1(1), -4e6 * b.area[1]);
  EXPECT_EQ(g->GetCellData()->GetArray("normal_broken")->GetTuple1(0), 1);
  EXPECT_EQ(g->GetCellData()->GetArray("released")->GetTuple1(0), 1);
  EXPECT_EQ(g->GetCellData()->GetArray("released")->GetTuple1(1), 0);
  EXPECT_NEAR(g->GetCellData()->GetArray("opening")->GetTuple1(0), 0.0, 1e-15);
  std::filesystem::remove(file);
}
