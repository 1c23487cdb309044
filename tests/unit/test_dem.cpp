// The elastic cohesive link and the explicit loop against hand calculations.
#include <gtest/gtest.h>
#include <omp.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <numbers>
#include <random>

#include "demix/analysis/strain_fit.hpp"
#include "demix/core/error.hpp"
#include "demix/dem/pair_stiffness.hpp"
#include "demix/dem/time_step.hpp"
#include "demix/mesh/gmsh_mesher.hpp"
#include "demix/packing/sphere_padder.hpp"
#include "demix/model/model.hpp"
#include "demix/model/spectral_step.hpp"
#include <Eigen/Eigenvalues>
#include "support.hpp"

using namespace demix;
using test_support::withStep;

// Count C++ heap allocations, to check that a time step makes none.
static std::atomic<long> gAllocations{0};
void* operator new(std::size_t n) {
  ++gAllocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace {

MicroMacroParams concrete() { return {30e9, 0.2, 4.0, 1.0, 1.0}; }

// Two spheres of radii 1 and 2 mm, 3 mm apart along x, linked.
struct Pair {
  Particles p;
  CohesiveLinks l;
  Pair() {
    Assembly a;
    a.add(Vec3(0, 0, 0), 1e-3, 1);
    a.add(Vec3(3e-3, 0, 0), 2e-3, 1);
    p = Particles::fromAssembly(a, 2400);
    l = createLinks(p, 1.01, concrete());
  }
  LinkForces update(double dt) {
    return updateElasticLink(l.state[0], l.shareI[0], p.position[0], p.position[1], p.velocity[0], p.velocity[1],
                             p.angularVelocity[0], p.angularVelocity[1], dt);
  }
};

}  // namespace

TEST(ElasticLink, StiffnessOfEquationOne) {
  // S_int = pi (1 mm)^2, D = 3 mm; (1 + 4) / (1 (1.2) + 1 (1 - 0.8)) = 5 / 1.4.
  LinkStiffness k = linkStiffness(concrete(), 1e-3, 2e-3, 3e-3);
  const double kn = 30e9 * std::numbers::pi * 1e-6 / 3e-3 * 5.0 / 1.4;
  EXPECT_NEAR(k.normal, kn, 1e-9 * kn);
  EXPECT_NEAR(k.shear, kn * 0.2 / 1.2, 1e-9 * kn);
}

TEST(ElasticLink, BadParametersNameTheKey) {
  auto msg = [](MicroMacroParams p) { return test_support::errorOf([&] { validate(p); }); };
  MicroMacroParams p = concrete();
  p.poissonRatio = 0.5;
  EXPECT_NE(msg(p).find("material.poisson_ratio"), std::string::npos);
  p = concrete();
  p.youngModulus = 0;
  EXPECT_NE(msg(p).find("material.young_modulus"), std::string::npos);
  p = concrete();
  p.beta = -3;
  EXPECT_NE(msg(p).find("non-positive normal stiffness"), std::string::npos);
  p = concrete();
  p.alpha = 6;  // 1 - alpha nu < 0
  EXPECT_NE(msg(p).find("negative shear stiffness"), std::string::npos);
}

TEST(ElasticLink, TensionAndCompression) {
  Pair pair;
  const double kn = pair.l.state[0].kn, delta = 1e-7;
  pair.p.position[1].x() += delta;
  LinkForces f = pair.update(1e-8);
  EXPECT_NEAR(f.normalForce, kn * delta, 1e-6 * kn * delta);
  EXPECT_NEAR(f.forceOnI.x(), kn * delta, 1e-6 * kn * delta);  // I is pulled towards J
  EXPECT_NEAR(f.couple.norm(), 0.0, 1e-20);
  pair.p.position[1].x() -= 2 * delta;
  f = pair.update(1e-8);
  EXPECT_NEAR(f.forceOnI.x(), -kn * delta, 1e-6 * kn * delta);  // pushed away
}

TEST(ElasticLink, ShearForceTorquesAndMomentBalance) {
  Pair pair;
  const double ks = pair.l.state[0].ks, v = 0.01, dt = 1e-7;
  pair.p.velocity[1] = Vec3(0, v, 0);  // J slides along y
  LinkForces f = pair.update(dt);
  EXPECT_NEAR(f.forceOnI.y(), ks * v * dt, 1e-9 * ks * v * dt);
  EXPECT_NEAR(f.forceOnI.x(), 0.0, 1e-12);
  // Lever arms split D = 3 mm in the ratio of the radii: 1 mm on I, 2 mm on J.
  const double fs = ks * v * dt, share = pair.l.shareI[0];
  EXPECT_DOUBLE_EQ(share, 1.0 / 3.0);
  EXPECT_NEAR(share * f.couple.z(), 1e-3 * fs, 1e-9 * 1e-3 * fs);
  EXPECT_NEAR((1 - share) * f.couple.z(), 2e-3 * fs, 1e-9 * 2e-3 * fs);
  // Moment balance about the origin: x_i x F + x_j x (-F) + T_i + T_j = 0.
  Vec3 m = pair.p.position[0].cross(f.forceOnI) - pair.p.position[1].cross(f.forceOnI) + f.couple;
  EXPECT_LT(m.norm(), 1e-12 * 3e-3 * fs);
  // Spinning I about z moves its lever end (1 mm) along y like J's slide, opposite sign.
  Pair spin;
  spin.p.angularVelocity[0] = Vec3(0, 0, v / 1e-3);
  LinkForces g = spin.update(dt);
  EXPECT_NEAR(g.forceOnI.y(), -ks * v * dt, 1e-9 * ks * v * dt);
}

TEST(ElasticLink, RigidRotationCreatesNoForceAndCarriesAnExistingOne) {
  Pair pair;
  const double dt = 1e-7;
  // Load in shear along z first, then stop.
  pair.p.velocity[1] = Vec3(0, 0, 0.02);
  pair.update(dt);
  pair.p.velocity[1] = Vec3::Zero();
  const Vec3 fs0 = pair.l.state[0].shearForce;
  ASSERT_GT(fs0.norm(), 0);
  // Rigid rotation of the pair about y through I, omega = 100 rad/s, 2000 steps:
  // exact positions, velocities omega x r at mid-step, spins omega.
  const Vec3 omega(0, 100.0, 0);
  const Vec3 r0 = pair.p.position[1] - pair.p.position[0];
  LinkForces f{};
  double angle = 0;
  for (int s = 0; s < 2000; ++s) {
    angle += omega.norm() * dt;
    Eigen::AngleAxisd R(angle, omega.normalized()), Rmid(angle - 0.5 * omega.norm() * dt, omega.normalized());
    pair.p.position[1] = pair.p.position[0] + R * r0;
    pair.p.velocity[1] = omega.cross(Rmid * r0);
    pair.p.angularVelocity[0] = pair.p.angularVelocity[1] = omega;
    f = pair.update(dt);
  }
  const Eigen::AngleAxisd R(angle, omega.normalized());
  // Round-off only: the length is kept to machine precision.
  EXPECT_NEAR(f.normalForce, 0.0, 1e-12 * pair.l.state[0].kn * pair.l.state[0].restLength);
  // The shear force turned with the pair, magnitude kept (0.1 % over 0.02 rad).
  EXPECT_NEAR(pair.l.state[0].shearForce.norm(), fs0.norm(), 1e-3 * fs0.norm());
  EXPECT_LT((pair.l.state[0].shearForce - R * fs0).norm(), 2e-3 * fs0.norm());
}

TEST(ElasticLink, SpinAboutTheAxisTurnsTheShearForce) {
  Pair pair;
  pair.p.velocity[1] = Vec3(0, 0.02, 0);
  pair.update(1e-7);
  pair.p.velocity[1] = Vec3::Zero();
  const Vec3 fs0 = pair.l.state[0].shearForce;
  // Both spheres spin together about x (the link axis): no relative motion.
  pair.p.angularVelocity[0] = pair.p.angularVelocity[1] = Vec3(1000, 0, 0);
  for (int s = 0; s < 1000; ++s) pair.update(1e-6);  // 1 rad
  const Vec3 expected = Eigen::AngleAxisd(1.0, Vec3::UnitX()) * fs0;
  EXPECT_LT((pair.l.state[0].shearForce - expected).norm(), 2e-3 * fs0.norm());
}

namespace {
Assembly smallSample() {
  ShapeSpec box;
  box.size = {0.05, 0.05, 0.1};
  TetMesh mesh = meshShape(box, 0.05 / 3);
  return padMesh(mesh, PaddingParams{});
}

Model vibratingSample(const Assembly& a) {
  Particles p = Particles::fromAssembly(a, 2400);
  CohesiveLinks l = createLinks(p, 1.2, concrete());
  std::mt19937 rng(11);
  std::normal_distribution<double> g(0, 0.01);
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.velocity[i] = Vec3(g(rng), g(rng), g(rng));
    p.angularVelocity[i] = Vec3(g(rng), g(rng), g(rng)) / p.radius[i];
  }
  double dt = 0.5 * criticalTimeStep(p, l).critical;
  return withStep(Model(std::move(p), std::move(l), {}), dt);
}
}  // namespace

TEST(Particles, AssemblyWeighsDensityTimesItsMeshedVolume) {
  // Two spheres, 1 and 2 mm, standing for 1.5 x their volume of concrete:
  // each mass grows by 1.5, the total is rho V, and I stays 2/5 m R^2.
  Assembly a;
  a.add(Vec3(0, 0, 0), 1e-3, 1);
  a.add(Vec3(3e-3, 0, 0), 2e-3, 1);
  const double spheres = 4.0 / 3.0 * std::numbers::pi * (1e-9 + 8e-9);
  a.volume = 1.5 * spheres;
  EXPECT_DOUBLE_EQ(massScale(a), 1.5);
  const Particles p = Particles::fromAssembly(a, 2400);
  EXPECT_NEAR(p.mass[0] + p.mass[1], 2400 * a.volume, 1e-12 * 2400 * a.volume);
  EXPECT_NEAR(p.mass[1] / p.mass[0], 8, 1e-12);
  EXPECT_NEAR(p.inertia[1], 0.4 * p.mass[1] * 4e-6, 1e-15 * p.inertia[1]);
  // Without a known volume the spheres are of density rho themselves.
  a.volume = 0;
  EXPECT_EQ(massScale(a), 1);
  EXPECT_NEAR(Particles::fromAssembly(a, 2400).mass[0], 2400 * 4.0 / 3.0 * std::numbers::pi * 1e-9, 1e-18);
}

TEST(Particles, APaddedBoxWeighsWhatItsConcreteWeighs) {
  // The figure: the padded assembly's mass is rho V_mesh within 0.5 %.
  ShapeSpec s;
  s.size = {0.06, 0.06, 0.06};
  PaddingParams pp;
  pp.rmin = 2.5e-3;
  pp.rmax = 5e-3;
  const TetMesh mesh = meshShape(s, 0.02);
  const Assembly a = padMesh(mesh, pp);
  const Particles p = Particles::fromAssembly(a, 2400);
  double m = 0;
  for (double mi : p.mass) m += mi;
  EXPECT_NEAR(m, 2400 * mesh.volume(), 5e-3 * 2400 * mesh.volume());
  EXPECT_NEAR(mesh.volume(), 0.06 * 0.06 * 0.06, 1e-9);
  EXPECT_GT(massScale(a), 1.3);  // a padding fills well under 0.77
}

TEST(ExplicitLoop, FreeVibrationConservesEnergy) {
  // No damping, no load: kinetic + elastic stays constant over many periods
  // of the highest modes (2000 steps at half the critical step).
  Assembly a = smallSample();
  Model s = vibratingSample(a);
  const Energies e0 = s.energies();
  double lo = 1e300, hi = 0;
  for (int k = 0; k < 40; ++k) {
    s.run(50);
    Energies e = s.energies();
    lo = std::min(lo, e.kinetic + e.elastic);
    hi = std::max(hi, e.kinetic + e.elastic);
  }
  const double total0 = e0.kinetic + e0.elastic;
  EXPECT_GT(s.energies().elastic, 0.1 * total0);  // energy did flow into the links
  // Central differences with half-step velocities: a bounded O(dt^2) wobble, stated at 3 %.
  EXPECT_LT(hi / total0 - 1, 0.03);
  EXPECT_GT(lo / total0 - 1, -0.03);
}

TEST(ExplicitLoop, SameBitsOnOneAndTwoThreads) {
  Assembly a = smallSample();
  auto runWith = [&](int threads) {
    omp_set_num_threads(threads);
    Model s = vibratingSample(a);
    s.run(300);
    return std::make_pair(s.particles().position, s.energies().elastic);
  };
  auto one = runWith(1);
  auto two = runWith(2);
  omp_set_num_threads(omp_get_num_procs());
  ASSERT_EQ(one.first.size(), two.first.size());
  for (std::size_t i = 0; i < one.first.size(); ++i)
    for (int c = 0; c < 3; ++c) ASSERT_EQ(one.first[i][c], two.first[i][c]) << "particle " << i;
  EXPECT_EQ(one.second, two.second);
}

namespace {
// A 10 mm slab along the top face, moved 1 um along z over 0.1 ms.
ZoneSpec topSlab() {
  ZoneSpec top;
  top.name = "top";
  top.face = "zmax";
  top.thickness = 0.01;
  top.displacement = Vec3(0, 0, 1e-6);
  top.duration = 1e-4;
  return top;
}
}  // namespace

TEST(ExplicitLoop, AStepAllocatesNothing) {
  Assembly a = smallSample();
  Particles p = Particles::fromAssembly(a, 2400);
  std::vector<Zone> zones{makeZone(topSlab(), p, nullptr)};
  CohesiveLinks l = createLinks(p, 1.2, concrete());
  const double dt = 0.5 * criticalTimeStep(p, l).critical;
  Model s = withStep(Model(std::move(p), std::move(l), std::move(zones)), dt);
  s.run(5);
  const long before = gAllocations.load();
  s.run(200);
  EXPECT_EQ(gAllocations.load(), before);
}

TEST(ExplicitLoop, AZonesFreeComponentsAndSpinCountAsKineticEnergy) {
  // A slab that imposes only z (a frictionless platen): its DEs still move
  // sideways and spin by Newton, and that energy is the sample's. Only the
  // imposed z belongs to the loading device.
  Assembly a = smallSample();
  Particles p = Particles::fromAssembly(a, 2400);
  ZoneSpec top = topSlab();
  top.imposed = {false, false, true};
  std::vector<Zone> zones{makeZone(top, p, nullptr)};
  ASSERT_FALSE(zones[0].members.empty());
  const int i = zones[0].members.front();
  for (std::size_t k = 0; k < p.size(); ++k) p.velocity[k].setZero(), p.angularVelocity[k].setZero();
  p.velocity[i] = Vec3(0.3, -0.4, 2.0);
  p.angularVelocity[i] = Vec3(10, 0, -5);
  const double m = p.mass[i], inertia = p.inertia[i];
  CohesiveLinks l = createLinks(p, 1.2, concrete());
  Model s(std::move(p), std::move(l), std::move(zones));
  const double expected = 0.5 * m * (0.3 * 0.3 + 0.4 * 0.4) + 0.5 * inertia * (100 + 25);
  EXPECT_NEAR(s.energies().kinetic, expected, 1e-12 * expected);
}

TEST(StrainFit, RecoversAnAffineField) {
  Assembly a = smallSample();
  Particles p = Particles::fromAssembly(a, 2400);
  Eigen::Matrix3d G;
  G << 1e-4, 2e-5, 0, -3e-5, -2e-5, 1e-5, 0, 4e-5, 5e-5;
  for (std::size_t i = 0; i < p.size(); ++i) p.position[i] = p.initialPosition[i] + G * p.initialPosition[i] + Vec3(1, 2, 3) * 1e-6;
  StrainFit f = fitStrain(p);
  EXPECT_LT((f.gradient - G).norm(), 1e-12);
  EXPECT_LT((f.strain - 0.5 * (G + G.transpose())).norm(), 1e-12);
}

TEST(PairStiffness, IsTheLinkLawsTangent) {
  // A small motion over one step of 1 s: the law's force and torques on I
  // are -K u of the pair's stiffness, to first order in the motion.
  Pair pair;
  const Vec3 axis = Vec3(1, 2, -0.5).normalized();
  pair.p.position[1] = pair.p.initialPosition[1] = 3e-3 * axis;
  pair.l = createLinks(pair.p, 1.01, concrete());
  const LinkState s0 = pair.l.state[0];
  const double eps = 1e-9;
  const Vec3 ui(0.3, -0.7, 0.2), ti(150, 40, -90), uj(-0.4, 0.1, 0.9), tj(-60, 120, 30);
  pair.p.position[0] += eps * ui, pair.p.position[1] += eps * uj;
  pair.p.velocity[0] = eps * ui, pair.p.velocity[1] = eps * uj;
  pair.p.angularVelocity[0] = eps * ti, pair.p.angularVelocity[1] = eps * tj;
  const LinkForces f = pair.update(1.0);
  Vec3 kui = Vec3::Zero(), kti = Vec3::Zero(), kuj = Vec3::Zero(), ktj = Vec3::Zero();
  const double ai = pair.l.shareI[0] * s0.restLength;
  addPairStiffness(s0.kn, s0.ks, 0, axis, ai, s0.restLength - ai, ui, ti, uj, tj, kui, kti, kuj, ktj);
  const double scale = s0.kn * eps;  // a force of the motion's size [N]
  EXPECT_LT((f.forceOnI + eps * kui).norm(), 1e-6 * scale);
  EXPECT_LT((pair.l.shareI[0] * f.couple + eps * kti).norm(), 1e-6 * scale * s0.restLength);
  EXPECT_LT(((1 - pair.l.shareI[0]) * f.couple + eps * ktj).norm(), 1e-6 * scale * s0.restLength);
  EXPECT_LT((kui + kuj).norm(), 1e-12 * s0.kn);  // it balances
}

TEST(SpectralStep, ANormalSpringAloneGivesTheTwoMassOscillator) {
  // Without shear the pair's only mode is axial: omega^2 = K_N (1/m_I + 1/m_J).
  Pair pair;
  pair.l.state[0].ks = 0;
  Model m(std::move(pair.p), std::move(pair.l), {});
  const Particles& p = m.particles();
  const double kn = m.stores().links.state[0].kn;
  const double omega2 = kn * (1 / p.mass[0] + 1 / p.mass[1]);
  const CriticalStep c = m.criticalStep(TimeStepBound::Spectral);
  EXPECT_NEAR(c.step, 2 / std::sqrt(omega2), 1e-9 * c.step);
}

TEST(SpectralStep, FindsTheLargestEigenvalueOfAPackingsStiffness) {
  // The links of a small sample: K assembled column by column from the
  // links' product and solved densely; Lanczos within its 2e-3.
  ShapeSpec box;
  box.size = {0.02, 0.02, 0.03};
  PaddingParams coarse;
  coarse.rmin = 1.2e-3, coarse.rmax = 3.6e-3;
  Assembly a = padMesh(meshShape(box, 0.01), coarse);
  Particles p = Particles::fromAssembly(a, 2400);
  CohesiveLinks l = createLinks(p, 1.2, concrete());
  Model m(std::move(p), std::move(l), {});
  const Stores& s = m.stores();
  const std::size_t n = s.particles.size(), dofs = 6 * n;
  ASSERT_LT(dofs, 3000u);
  const ForceContributor* links = nullptr;
  for (const ForceContributor& c : forceContributors())
    if (std::string(c.name) == "cohesive_links") links = &c;
  ASSERT_TRUE(links && links->stiffness);
  Eigen::MatrixXd A(dofs, dofs);
  DeMotion u(n), ku(n);
  auto scale = [&](std::size_t r) {
    return 1 / std::sqrt(r % 6 < 3 ? s.particles.mass[r / 6] : s.particles.inertia[r / 6]);
  };
  for (std::size_t c = 0; c < dofs; ++c) {
    u.setZero(), ku.setZero();
    (c % 6 < 3 ? u.move : u.turn)[c / 6][c % 3] = scale(c);
    links->stiffness(s, u, ku);
    for (std::size_t r = 0; r < dofs; ++r) A(r, c) = (r % 6 < 3 ? ku.move : ku.turn)[r / 6][r % 3] * scale(r);
  }
  EXPECT_LT((A - A.transpose()).norm(), 1e-9 * A.norm());
  const double exact = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(A, Eigen::EigenvaluesOnly).eigenvalues()(dofs - 1);
  const SpectrumEstimate e = largestEigenvalue(s.particles.mass, s.particles.inertia,
                                               [&](const DeMotion& x, DeMotion& kx) { links->stiffness(s, x, kx); });
  EXPECT_GE(e.omega2, exact * (1 - 1e-9));  // the Ritz value plus its residual: on the safe side
  EXPECT_LE(e.omega2, exact * (1 + 2e-3 + 1e-9));
  // Against the Gershgorin bound per DE: longer, never shorter.
  const double gershgorin = criticalTimeStep(s.particles, s.links).critical;
  const CriticalStep spectral = m.criticalStep(TimeStepBound::Spectral);
  EXPECT_NEAR(spectral.step, 2 / std::sqrt(e.omega2), 1e-12 * spectral.step);
  EXPECT_GT(spectral.step, gershgorin);
  EXPECT_NEAR(m.criticalStep(TimeStepBound::Gershgorin).step, gershgorin, 1e-15);
  std::printf("%zu DEs: spectral step %.4g s, Gershgorin %.4g s (x%.3f), %d iterations\n", n, spectral.step, gershgorin,
              spectral.step / gershgorin, e.iterations);
}

TEST(CriticalStep, RollingResistanceCountsAsIfEveryLinkHadBroken) {
  // Two linked spheres, 1 and 2 mm. Without rolling the small one's
  // rotation sets the step through its shear spring, k_s a_I (a_I + a_J);
  // rolling adds beta_r K_S Rbar^2 to that row.
  Assembly a;
  a.add(Vec3(0, 0, 0), 1e-3, 1);
  a.add(Vec3(3e-3, 0, 0), 2e-3, 1);
  const Particles p = Particles::fromAssembly(a, 2400);
  CohesiveLinks l = createLinks(p, 1.2, concrete());
  ASSERT_EQ(l.size(), 1u);
  const LinkState& s = l.state[0];
  const double ai = l.shareI[0] * s.restLength, aj = s.restLength - ai;
  auto rotational = [&](double k) { return 2.0 / std::sqrt(2.0 * k / p.inertia[0]); };
  enableFracture(l, p, {3e6, 6e6, 0.26, 5});
  const TimeStepEstimate plain = criticalTimeStep(p, l);
  const double spring = s.ks * ai * (ai + aj);
  EXPECT_LE(plain.critical, rotational(spring) * (1 + 1e-12));
  enableFracture(l, p, {3e6, 6e6, 0.26, 5}, {}, 0.26, RollingParams{2, 0.3});
  const TimeStepEstimate rolling = criticalTimeStep(p, l);
  const double rbar = 2 * 1e-3 * 2e-3 / 3e-3;
  EXPECT_TRUE(rolling.rotational);
  EXPECT_EQ(rolling.particle, 0);
  EXPECT_NEAR(rolling.critical, rotational(spring + 2 * s.ks * rbar * rbar), 1e-12 * rolling.critical);
  EXPECT_LT(rolling.critical, plain.critical);
  // A rolling dashpot of ratio 0.3 shortens it by sqrt(1 + 0.09) - 0.3 = 0.7440.
  enableFracture(l, p, {3e6, 6e6, 0.26, 5}, {}, 0.26, RollingParams{2, 0.3, 0.3});
  EXPECT_NEAR(criticalTimeStep(p, l).critical, 0.74403065 * rolling.critical, 1e-8 * rolling.critical);
}
