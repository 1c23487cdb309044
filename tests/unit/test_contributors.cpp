// The force-contributor table's conformance (what every entry declares),
// and the damping contributor against hand calculations: the entry that
// the table alone wires into the scenario, the balance, the checkpoints
// and the outputs.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <string>

#include "demix/core/error.hpp"
#include "demix/dem/time_step.hpp"
#include "demix/io/checkpoint.hpp"
#include "demix/io/scenario.hpp"
#include "demix/mesh/gmsh_mesher.hpp"
#include "demix/model/model.hpp"
#include "demix/packing/sphere_padder.hpp"
#include "support.hpp"

using namespace demix;
namespace fs = std::filesystem;

namespace {

fs::path scenarioFile(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / ("demix_contributors_" + name);
  std::ofstream(p) << text;
  return p;
}

// A value inside the key's range, away from its default.
double insideRange(const ContributorKey& k) {
  const double hi = std::min(k.hi, k.lo + 1);
  return k.lo + 0.375 * (hi - k.lo);
}

// One free DE of 1 mm, nothing linked: what the damping does, alone.
Model freeSphere(const ContributorKeys& keys, double dt) {
  Assembly a;
  a.add(Vec3(0, 0, 0), 1e-3, 1);
  Particles p = Particles::fromAssembly(a, 2400);
  p.velocity[0] = Vec3(1, 0, 0);
  p.angularVelocity[0] = Vec3(0, 0, 10);
  CohesiveLinks none = createLinks(p, 1.2, {30e9, 0.2, 4.0, 1.0, 1.0});  // a lone DE: no link, an empty CSR
  Model m(std::move(p), std::move(none), {});
  m.configure(keys);
  return test_support::withStep(std::move(m), dt);
}

// A small linked block, every DE given a random velocity and spin.
Model vibratingBlock(const ContributorKeys& keys) {
  static const Assembly a = [] {
    ShapeSpec box;
    box.size = {0.05, 0.05, 0.1};
    return padMesh(meshShape(box, 0.05 / 3), PaddingParams{});
  }();
  Particles p = Particles::fromAssembly(a, 2400);
  CohesiveLinks l = createLinks(p, 1.2, {30e9, 0.2, 4.0, 1.0, 1.0});
  std::mt19937 rng(7);
  std::normal_distribution<double> g(0, 0.01);
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.velocity[i] = Vec3(g(rng), g(rng), g(rng));
    p.angularVelocity[i] = Vec3(g(rng), g(rng), g(rng)) / p.radius[i];
  }
  const double dt = 0.5 * criticalTimeStep(p, l).critical;
  Model m(std::move(p), std::move(l), {});
  m.configure(keys);
  return test_support::withStep(std::move(m), dt);
}

std::size_t indexOf(const char* name) {
  const auto table = forceContributors();
  for (std::size_t k = 0; k < table.size(); ++k)
    if (std::string(table[k].name) == name) return k;
  return table.size();
}

}  // namespace

TEST(ContributorTable, EveryEntryIsNamedOnceAndEveryKeyHasAUnitADocAndADefaultInItsRange) {
  std::set<std::string> names, paths;
  for (const ForceContributor& c : forceContributors()) {
    ASSERT_NE(c.name, nullptr);
    EXPECT_TRUE(names.insert(c.name).second) << c.name;
    ASSERT_NE(c.present, nullptr) << c.name;
    ASSERT_NE(c.compute, nullptr) << c.name;
    if (!c.keys.empty()) EXPECT_NE(c.attach, nullptr) << c.name << " declares keys but nothing reads them";
    for (const ContributorKey& k : c.keys) {
      const std::string path = k.path;
      EXPECT_TRUE(paths.insert(path).second) << path;
      EXPECT_NE(path.find('.'), std::string::npos) << path << ": a key lives in a section";
      EXPECT_EQ(std::string(k.unit).front(), '[') << path << ": its unit, [-] if none";
      EXPECT_GT(std::string(k.doc).size(), 20u) << path << ": one line of documentation";
      EXPECT_LE(k.lo, k.byDefault) << path;
      if (k.hiOpen) EXPECT_LT(k.byDefault, k.hi) << path;
      else EXPECT_LE(k.byDefault, k.hi) << path;
    }
  }
  EXPECT_LE(forceContributors().size(), kMaxContributors);
  EXPECT_FALSE(paths.empty());
}

TEST(ContributorTable, EveryDeclaredKeyIsReadFromTheScenarioAndCheckedAgainstItsRange) {
  std::string text;
  std::string section;
  for (const ContributorKey* k : contributorKeys()) {
    const std::string path = k->path, sec = path.substr(0, path.find('.'));
    if (sec != section) text += "[" + sec + "]\n", section = sec;
    text += path.substr(path.find('.') + 1) + " = " + std::to_string(insideRange(*k)) + "\n";
  }
  const Scenario s = loadScenario(scenarioFile("keys.toml", text).string());
  for (const ContributorKey* k : contributorKeys())
    EXPECT_NEAR(s.contributorKeys.at(k->path), insideRange(*k), 1e-6) << k->path;
  // Left out: its default. Out of range: refused, naming the key.
  const Scenario none = loadScenario(scenarioFile("none.toml", "title = \"x\"\n").string());
  for (const ContributorKey* k : contributorKeys()) EXPECT_EQ(none.contributorKeys.at(k->path), k->byDefault);
  const ContributorKey* first = contributorKeys().front();
  const std::string path = first->path;
  const std::string bad = "[" + path.substr(0, path.find('.')) + "]\n" + path.substr(path.find('.') + 1) + " = " +
                          std::to_string(first->lo - 1) + "\n";
  const std::string e = test_support::errorOf([&] { loadScenario(scenarioFile("bad.toml", bad).string()); });
  EXPECT_NE(e.find("key '" + path + "': expected a value in"), std::string::npos) << e;
}

TEST(Damping, OffByDefaultTheModelCarriesNothingOfIt) {
  Model m = freeSphere({}, 1e-6);
  EXPECT_FALSE(forceContributors()[indexOf("damping")].present(m.stores()));
  m.run(10);
  EXPECT_DOUBLE_EQ(m.particles().velocity[0].x(), 1.0);  // nothing acts on a free DE
}

TEST(Damping, MassProportionalTakesCmvAStep) {
  // v_{n+1} = v_n - c v_n dt: (1 - c dt)^n after n steps, on the spin too.
  const double c = 1000, dt = 1e-5;
  Model m = freeSphere({{"damping.mass_proportional", c}}, dt);
  const double mass = m.particles().mass[0], inertia = m.particles().inertia[0];
  m.run(20);
  const double decay = std::pow(1 - c * dt, 20);
  EXPECT_NEAR(m.particles().velocity[0].x(), decay, 1e-12);
  EXPECT_NEAR(m.particles().angularVelocity[0].z(), 10 * decay, 1e-11);
  // What it took is the kinetic energy lost, to O(c dt) of the step's discretisation.
  const double lost = 0.5 * mass * (1 - decay * decay) + 0.5 * inertia * 100 * (1 - decay * decay);
  const Energies e = m.energies();
  EXPECT_NEAR(e.byContributor[indexOf("damping")], lost, 0.02 * lost);
  EXPECT_NEAR(e.kinetic + e.byContributor[indexOf("damping")], 0.5 * mass + 0.5 * inertia * 100, 0.01 * lost);
}

TEST(Damping, NonViscousTakesLambdaOfTheForceAgainstTheMotion) {
  // A DE falling from rest under g: at rest the first step is undamped, then
  // each step adds (1 - lambda) g dt: v_n = g dt (1 + (n - 1)(1 - lambda)).
  const double lambda = 0.4, dt = 1e-5, g = 9.81;
  Model m = freeSphere({{"damping.non_viscous", lambda}}, dt);
  m.particles().velocity[0].setZero();
  m.particles().angularVelocity[0].setZero();
  m.setGravity(Vec3(0, 0, -g));
  m.run(50);
  EXPECT_NEAR(m.particles().velocity[0].z(), -g * dt * (1 + 49 * (1 - lambda)), 1e-12);
  // The work of gravity went into motion and the damping; the damping's
  // share is lambda of the work done against the motion.
  const Energies e = m.energies();
  const double damping = e.byContributor[indexOf("damping")];
  // 3 %: the first step, undamped, is 1 of 50 (2 % of the travel), and the work is read from positions.
  EXPECT_NEAR(e.work, e.kinetic + damping, 0.03 * e.work);
  EXPECT_NEAR(damping / e.work, lambda, 0.03);
}

TEST(Damping, ABlockClosesTheBalanceRestartsBitForBitAndGivesTheSameBitsOnTwoThreads) {
  const ContributorKeys keys{{"damping.non_viscous", 0.2}, {"damping.mass_proportional", 50}};
  {
    Model m = vibratingBlock(keys);
    const Energies e0 = m.energies();
    m.run(600);
    const Energies e = m.energies();
    const double damping = e.byContributor[indexOf("damping")];
    EXPECT_GT(damping, 0.3 * (e0.kinetic + e0.elastic));  // it took much of the motion (0 without it)
    // 3 %: the undamped block's own wobble of kinetic + elastic (ExplicitLoop.FreeVibrationConservesEnergy).
    EXPECT_NEAR(e.kinetic + e.elastic + damping, e0.kinetic + e0.elastic, 0.03 * (e0.kinetic + e0.elastic));
  }
  {  // a checkpoint in the middle: the state, the damping's work with it
    Model a = vibratingBlock(keys);
    a.run(200);
    const fs::path file = fs::temp_directory_path() / "demix_damping.h5";
    writeCheckpoint(file, CheckpointInfo{"test", "damping", "", "", a.steps(), a.time()},
                    test_support::modelArchive(a));
    Model b = vibratingBlock(keys);
    readCheckpoint(file, test_support::modelArchive(b));
    a.run(100);
    b.run(100);
    for (std::size_t i = 0; i < a.particles().size(); ++i)
      for (int c = 0; c < 3; ++c) ASSERT_EQ(a.particles().position[i][c], b.particles().position[i][c]) << i;
    EXPECT_EQ(a.energies().byContributor[indexOf("damping")], b.energies().byContributor[indexOf("damping")]);
  }
  test_support::expectSameBitsOnOneAndTwoThreads([&](int threads) {
    omp_set_num_threads(threads);
    Model m = vibratingBlock(keys);
    m.run(300);
    std::vector<double> out;
    for (const Vec3& x : m.particles().position) out.insert(out.end(), {x.x(), x.y(), x.z()});
    out.push_back(m.energies().byContributor[indexOf("damping")]);
    return out;
  });
}
