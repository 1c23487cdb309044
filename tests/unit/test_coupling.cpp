// DE-FE unilateral contact in the one time loop: impacts that conserve
// momentum and energy, penetration against the penalty estimate, a DE block
// resting on a support, and the same bits on 1 and 2 threads.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <filesystem>
#include <numbers>

#include "demix/coupling/fe_contact.hpp"
#include "demix/coupling/fe_setup.hpp"
#include "demix/fem/bar_contact.hpp"
#include "demix/fem/fe_model.hpp"
#include "demix/io/checkpoint.hpp"
#include "demix/mesh/gmsh_mesher.hpp"
#include "demix/model/model.hpp"
#include "support.hpp"

using namespace demix;
using test_support::withStep;

namespace {

MicroMacroParams concrete() { return {30e9, 0.2, 4.0, 1.0, 1.0}; }

FeMaterial steel() {
  FeMaterial m;
  m.name = "steel";
  return m;
}

TetMesh box(const Vec3& lo, const Vec3& size, double h) {
  ShapeSpec s;
  s.kind = ShapeKind::Box;
  s.size = size;
  TetMesh m = meshShape(s, h);
  for (Vec3& x : m.nodes) x += lo;
  return m;
}

Model spheres(const Assembly& a, double range, double dt) {
  Particles p = Particles::fromAssembly(a, 2400);
  CohesiveLinks l = createLinks(p, range, concrete());
  return withStep(Model(std::move(p), std::move(l), {}), dt);
}

Vec3 momentum(const Model& s) {
  Vec3 m = Vec3::Zero();
  const Particles& p = s.particles();
  for (std::size_t i = 0; i < p.size(); ++i) m += p.mass[i] * p.velocity[i];
  const FeModel& fe = *s.fem();
  for (std::size_t i = 0; i < fe.nodes.size(); ++i)
    if (fe.nodes.body[i] < 0) m += fe.nodes.mass[i] * fe.nodes.velocity[i];
  for (const RigidBody& b : fe.bodies) m += b.mass * b.velocity;
  return m;
}

double total(const Energies& e) { return e.kinetic + e.elastic; }

// One 5 mm sphere at 1 m/s onto an FE target, no friction, no gravity.
struct Drop {
  Model solver;
  double mass, k, peakOverlap = 0, energy0 = 0, worstEnergy = 0;
  Vec3 momentum0;
  Drop(FeModel fe, const Vec3& centre, double dt) : solver(spheres(one(centre), 1.2, dt)) {
    solver.attachFem(std::move(fe), concrete(), 0.0);
    solver.particles().velocity[0] = Vec3(0, 0, -1);
    mass = solver.particles().mass[0];
    k = linkStiffness(concrete(), 5e-3, 5e-3, 5e-3).normal;
    momentum0 = momentum(solver);
    energy0 = total(solver.energies());
  }
  static Assembly one(const Vec3& c) {
    Assembly a;
    a.add(c, 5e-3, 1);
    return a;
  }
  // Energy at t as leapfrog conserves it: strain and penalty energy at t,
  // kinetic m v(t - dt/2) . v(t + dt/2) / 2 (the half-step kinetic energy
  // alone swings by a few % with the plate's fast modes).
  void run(long steps) {
    std::vector<Vec3> feBefore, feW;
    for (long s = 0; s < steps; ++s) {
      const FeModel& fe = *solver.fem();
      feBefore = fe.nodes.velocity;
      feW = fe.nodes.angularVelocity;
      const Vec3 deBefore = solver.particles().velocity[0];
      solver.step();
      peakOverlap = std::max(peakOverlap, solver.feContact()->maxOverlap());
      double kinetic = 0.5 * mass * deBefore.dot(solver.particles().velocity[0]);
      for (std::size_t i = 0; i < fe.nodes.size(); ++i)
        kinetic += 0.5 * fe.nodes.mass[i] * feBefore[i].dot(fe.nodes.velocity[i]) +
                   0.5 * fe.nodes.rotaryInertia[i] * feW[i].dot(fe.nodes.angularVelocity[i]);
      const Energies e = solver.energies();
      worstEnergy = std::max(worstEnergy, std::abs(kinetic + e.feStrain - energy0) / energy0);
    }
  }
};

}  // namespace

constexpr double kRadius = 5e-3;
// Time step: a twentieth of sqrt(m / k) of the sphere's penalty spring.
double contactStep() {
  const double m = 2400 * 4.0 / 3 * std::numbers::pi * std::pow(kRadius, 3);
  return 0.05 * std::sqrt(m / linkStiffness(concrete(), kRadius, kRadius, kRadius).normal);
}

TEST(FeProbe, NearestPicksTheNodeAtAPointAndBadProbesAreRefused) {
  // A 1 m bar of 10 elements: the node nearest x = 0.52 is the one at 0.5.
  FeModel fe;
  const int mat = fe.addMaterial(steel(), "test");
  fe.addBar("bar", {Vec3(0, 0, 0), Vec3(1, 0, 0)}, 0.02, 0.1, mat);
  const auto probes = resolveProbes(fe, {{"mid", "bar", "nearest", Vec3(0.52, 0, 0.01)}});
  ASSERT_EQ(probes[0].nodes.size(), 1u);
  EXPECT_NEAR(fe.nodes.initialPosition[probes[0].nodes[0]].x(), 0.5, 1e-12);
  EXPECT_GE(probes[0].element, 0);  // on a bar, `at` also picks the element
  EXPECT_NE(test_support::errorOf([&] { resolveProbes(fe, {{"p", "bar", "nearest", std::nullopt}}); })
                .find("fem.probe 'p': nodes = \"nearest\" needs the point 'at'"),
            std::string::npos);
  EXPECT_NE(test_support::errorOf([&] { resolveProbes(fe, {{"p", "nothing", "all", std::nullopt}}); })
                .find("no FE part is named 'nothing'"),
            std::string::npos);
}

TEST(FeContact, SphereOnRigidPlateGivesBackItsEnergy) {
  // A free rigid 40 x 40 x 10 mm steel plate. Momentum is conserved to
  // round-off; after the bounce, sphere + plate have the kinetic energy
  // the sphere brought within 0.5 %; the overlap peaks at the linear-spring
  // value v sqrt(m_eff / k) within 3 %.
  FeModel fe;
  const int mat = fe.addMaterial(steel(), "test");
  fe.addSolid("plate", box(Vec3(-0.02, -0.02, -0.01), Vec3(0.04, 0.04, 0.01), 0.01), mat, true);
  const double M = fe.bodies[0].mass;
  const double dt = contactStep();
  Drop d(std::move(fe), Vec3(0.001, 0.002, kRadius + 1e-7), dt);
  d.run(long(0.2e-6 / dt) + 200);  // through the whole contact (about 60 steps at this dt)
  const Vec3 dp = momentum(d.solver) - d.momentum0;
  EXPECT_LT(dp.norm(), 1e-12 * d.mass);
  EXPECT_GT(d.solver.particles().velocity[0].z(), 0) << "the sphere bounces back";
  EXPECT_EQ(d.solver.feContact()->active(), 0u);
  const double e = d.solver.energies().kinetic;
  EXPECT_NEAR(e, d.energy0, 0.005 * d.energy0);
  const double mEff = d.mass * M / (d.mass + M);
  const double expected = 1.0 * std::sqrt(mEff / d.k);
  EXPECT_NEAR(d.peakOverlap, expected, 0.03 * expected);
  EXPECT_LT(d.peakOverlap, 1e-3 * kRadius);
}

TEST(FeContact, SphereOnElasticPlateConservesMomentumAndEnergy) {
  // A free elastic steel plate: momentum to round-off; kinetic + strain +
  // penalty energy within 1 % (some stays as plate vibration).
  FeModel fe;
  const int mat = fe.addMaterial(steel(), "test");
  fe.addSolid("plate", box(Vec3(-0.02, -0.02, -0.01), Vec3(0.04, 0.04, 0.01), 0.01), mat, false);
  const double dt = std::min(contactStep(), 0.5 * fe.criticalTimeStep());
  Drop d(std::move(fe), Vec3(0.003, -0.001, kRadius + 1e-7), dt);
  d.run(long(4e-6 / dt));
  EXPECT_LT((momentum(d.solver) - d.momentum0).norm(), 1e-12 * d.mass);
  EXPECT_GT(d.solver.particles().velocity[0].z(), 0);
  EXPECT_LT(d.worstEnergy, 0.01);
  EXPECT_LT(d.peakOverlap, 1.05 * std::sqrt(d.mass / d.k));  // no deeper than against a rigid wall, +5 %
}

TEST(FeContact, SphereOnBeamConservesMomentumAndEnergy) {
  // A free 20 mm steel bar along x; the sphere falls on it between two nodes.
  FeModel fe;
  const int mat = fe.addMaterial(steel(), "test");
  fe.addBar("bar", {Vec3(-0.1, 0, 0), Vec3(0.1, 0, 0)}, 0.02, 0.02, mat);
  const double dt = std::min(contactStep(), 0.5 * fe.criticalTimeStep());
  Drop d(std::move(fe), Vec3(0.013, 0.001, std::sqrt(std::pow(0.01 + kRadius + 1e-7, 2) - 1e-6)), dt);
  d.run(long(4e-6 / dt));
  EXPECT_LT((momentum(d.solver) - d.momentum0).norm(), 1e-12 * d.mass);
  EXPECT_GT(d.solver.particles().velocity[0].z(), 0);
  EXPECT_LT(d.worstEnergy, 0.01);
  EXPECT_LT(d.peakOverlap, 1.05 * std::sqrt(d.mass / d.k));
}

namespace {
// A 3 x 3 x 3 lattice of linked 5 mm spheres resting on a steel support.
Model blockOnSupport(bool rigid, double& weight, const TetMesh& support) {
  Assembly a;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) a.add(Vec3(i, j, k) * 2 * kRadius, kRadius, 1);
  Model s = spheres(a, 1.5, 2 * contactStep());
  FeModel fe;
  const int mat = fe.addMaterial(steel(), "test");
  fe.addSolid("support", support, mat, rigid);
  NodeDrive hold;
  hold.name = "hold";
  if (rigid) hold.body = 0;
  else hold.nodes = fe.nodesOf(fe.parts[0], "zmin", "test");
  hold.fixRotation = true;
  fe.drives.push_back(hold);
  s.attachFem(std::move(fe), concrete(), std::tan(0.3));
  s.setGravity(Vec3(0, 0, -9.81));
  weight = 0;
  for (double m : s.particles().mass) weight += 9.81 * m;
  return s;
}
TetMesh supportMesh() { return box(Vec3(-0.01, -0.01, -kRadius - 0.01), Vec3(0.04, 0.04, 0.01), 0.01); }
}  // namespace

TEST(FeContact, BlockRestingOnSupportUnderGravity) {
  // The support's reaction, averaged over many periods of the block's
  // bounce on its contacts, equals the block's weight within 2 %.
  double W;
  Model s = blockOnSupport(true, W, supportMesh());
  double sum = 0;
  long n = 0;
  for (long k = 0; k < 30000; ++k) {
    s.step();
    if (k >= 5000) {
      sum += s.fem()->drives[0].reaction.z();
      ++n;
    }
  }
  EXPECT_NEAR(sum / n, W, 0.02 * W);
  EXPECT_GT(s.feContact()->active(), 0u);
}

TEST(FeContact, SameBitsOnOneAndTwoThreads) {
  const TetMesh support = supportMesh();
  auto runWith = [&](int threads) {
    omp_set_num_threads(threads);
    double W;
    Model s = blockOnSupport(false, W, support);
    for (auto& v : s.particles().velocity) v += Vec3(0.01, -0.02, 0.005);
    for (int k = 0; k < 2000; ++k) s.step();
    std::vector<double> out;
    for (const Vec3& x : s.particles().position) out.insert(out.end(), x.data(), x.data() + 3);
    for (const Vec3& x : s.fem()->nodes.position) out.insert(out.end(), x.data(), x.data() + 3);
    return out;
  };
  test_support::expectSameBitsOnOneAndTwoThreads(runWith);
}

namespace {
// A rigid steel block falling at 1 m/s onto a free 12 mm bar (FE-FE
// contact), and one DE far from both, in one Model.
Model blockOnBarModel() {
  static const TetMesh block = box(Vec3(0.025, -0.02, 0.006 + 2e-6), Vec3(0.05, 0.04, 0.02), 0.01);
  Assembly a;
  a.add(Vec3(0.05, 0.2, 0), kRadius, 1);
  Particles p = Particles::fromAssembly(a, 2400);
  CohesiveLinks l = createLinks(p, 1.2, concrete());
  Model m(std::move(p), std::move(l), {});
  FeModel fe;
  const int mat = fe.addMaterial(steel(), "test");
  fe.addBar("bar", {Vec3(0, 0, 0), Vec3(0.1, 0, 0)}, 0.012, 0.01, mat);
  fe.addSolid("block", block, mat, true);
  fe.setVelocity(fe.parts[1], Vec3(0, 0, -1));
  m.attachFem(std::move(fe), concrete(), std::tan(0.3));
  m.decideTimeStep(0, 0.5);
  return m;
}
}  // namespace

TEST(BarContact, InAModelItCountsInTheEnergiesAndRestartsBitForBit) {
  // Checkpointed while the block presses on the bar, the run goes on the
  // same bit for bit from the file; and the penalty's energy is in the
  // Model's balance: kinetic + elastic within 2 % of what the block
  // brought, where the penalty holds 11 % of it.
  const auto dir = std::filesystem::temp_directory_path() / "demix_bar_contact_checkpoint";
  std::filesystem::create_directories(dir);
  using test_support::modelArchive;
  Model a = blockOnBarModel();
  ASSERT_NE(a.barContact(), nullptr);
  const double brought = total(a.energies());
  long steps = 0;
  while (a.barContact()->active() == 0 && steps < 1000) a.run(1), ++steps;
  a.run(5);
  ASSERT_GT(a.barContact()->active(), 0u);
  const Energies during = a.energies();
  EXPECT_GT(a.barContact()->energy(), 0.05 * brought);   // 11 % of it then
  EXPECT_NEAR(total(during), brought, 0.02 * brought);    // 0.9 % off: kinetic at t - dt/2
  writeCheckpoint(dir / "bars.h5", {"test", "bars", "", "", a.steps(), a.time()}, modelArchive(a));
  a.run(300);
  Model b = blockOnBarModel();
  readCheckpoint(dir / "bars.h5", modelArchive(b));
  b.run(300);
  EXPECT_EQ(a.fem()->nodes.position, b.fem()->nodes.position);
  EXPECT_EQ(a.fem()->nodes.velocity, b.fem()->nodes.velocity);
  std::filesystem::remove_all(dir);
}
