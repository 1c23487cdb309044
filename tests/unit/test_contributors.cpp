// The force-contributor table's conformance (what every entry declares),
// the damping contributor against hand calculations (the entry that
// the table alone wires into the scenario, the balance, the checkpoints
// and the outputs), and every entry on one case that has them all.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <omp.h>

#include <cmath>
#include <cstring>
#include <map>
#include <memory>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <set>
#include <string>

#include "demix/core/error.hpp"
#include "demix/dem/time_step.hpp"
#include "demix/fem/fe_model.hpp"
#include "demix/io/checkpoint.hpp"
#include "demix/io/scenario.hpp"
#include "demix/mesh/gmsh_mesher.hpp"
#include "demix/model/model.hpp"
#include "demix/packing/sphere_padder.hpp"
#include "demix/run/run.hpp"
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
double insideRange(const ScenarioKey& k) {
  const double hi = std::min(k.range.hi, k.range.lo + 1);
  return k.range.lo + 0.375 * (hi - k.range.lo);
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

TEST(ContributorTable, EveryEntryIsNamedOnceAndItsKeysAreItsOwn) {
  std::set<std::string> names, paths;
  for (const ForceContributor& c : forceContributors()) {
    ASSERT_NE(c.name, nullptr);
    EXPECT_TRUE(names.insert(c.name).second) << c.name;
    ASSERT_NE(c.present, nullptr) << c.name;
    ASSERT_NE(c.compute, nullptr) << c.name;
    if (!c.keys.empty()) EXPECT_NE(c.attach, nullptr) << c.name << " declares keys but nothing reads them";
    for (const ScenarioKey& k : c.keys) EXPECT_TRUE(paths.insert(k.path).second) << k.path;
  }
  EXPECT_LE(forceContributors().size(), kMaxContributors);
  EXPECT_FALSE(paths.empty());
}

TEST(ScenarioKeys, EveryDeclaredKeyHasOneDeclarationAUnitADocAndADefaultOrSaysWhy) {
  std::set<std::string> paths;
  for (const ScenarioKey* k : scenarioKeys()) {
    const std::string path = k->path;
    EXPECT_TRUE(paths.insert(path).second) << path << " is declared twice";
    EXPECT_GT(std::string(k->doc).size(), 10u) << path << ": one line of documentation";
    if (k->numeric()) {
      EXPECT_EQ(std::string(k->unit).front(), '[') << path << ": its unit, [-] if none";
      const KeyRange& r = k->range;
      EXPECT_TRUE(r.lo < r.hi) << path;
      const bool inside = (r.loOpen ? k->byDefault > r.lo : k->byDefault >= r.lo) &&
                          (r.hiOpen ? k->byDefault < r.hi : k->byDefault <= r.hi);
      // A default outside the range stands for "not given" (0 for a required key, -1 for "as ramp"): the docs say what it means.
      if (!inside) EXPECT_NE(k->shown, nullptr) << path << ": its default " << k->byDefault << " is outside its range";
    } else {
      EXPECT_GT(std::string(k->unit).size(), 2u) << path << ": what it holds";
      EXPECT_NE(k->shown, nullptr) << path << ": its default, in words";
    }
  }
  for (const ScenarioKey* k : contributorKeys()) EXPECT_TRUE(paths.count(k->path)) << k->path;
}

TEST(ScenarioKeys, ANumberIsCheckedAgainstItsDeclaredRangeWithTheKeyInTheMessage) {
  // Keys read whatever else the scenario says: each refused out of its range, by its declaration alone.
  for (const char* path : {"dem.time_step_safety", "packing.overlap_tolerance", "calibration.tolerance", "output.frames",
                           "loading.strain", "fem.damping", "damping.non_viscous"}) {
    const ScenarioKey* k = nullptr;
    for (const ScenarioKey* o : scenarioKeys())
      if (std::string(o->path) == path) k = o;
    ASSERT_NE(k, nullptr) << path;
    const std::string p = path, section = p.substr(0, p.find('.')), key = p.substr(p.find('.') + 1);
    const std::string bad = "[" + section + "]\n" + key + " = " + (k->type == KeyType::Integer ? "-5" : "-0.5") + "\n";
    const std::string e = test_support::errorOf([&] { loadScenario(scenarioFile("bad.toml", bad).string()); });
    EXPECT_NE(e.find("key '" + p + "': expected " + (k->type == KeyType::Integer ? "an integer in" : "a value in")),
              std::string::npos)
        << e;
  }
}

TEST(ContributorTable, EveryDeclaredKeyIsReadFromTheScenarioAndCheckedAgainstItsRange) {
  std::string text;
  std::string section;
  for (const ScenarioKey* k : contributorKeys()) {
    const std::string path = k->path, sec = path.substr(0, path.find('.'));
    if (sec != section) text += "[" + sec + "]\n", section = sec;
    text += path.substr(path.find('.') + 1) + " = " + std::to_string(insideRange(*k)) + "\n";
  }
  const Scenario s = loadScenario(scenarioFile("keys.toml", text).string());
  for (const ScenarioKey* k : contributorKeys())
    EXPECT_NEAR(s.contributorKeys.at(k->path), insideRange(*k), 1e-6) << k->path;
  // Left out: its default. Out of range: refused, naming the key.
  const Scenario none = loadScenario(scenarioFile("none.toml", "title = \"x\"\n").string());
  for (const ScenarioKey* k : contributorKeys()) EXPECT_EQ(none.contributorKeys.at(k->path), k->byDefault);
  const ScenarioKey* first = contributorKeys().front();
  const std::string path = first->path;
  const std::string bad = "[" + path.substr(0, path.find('.')) + "]\n" + path.substr(path.find('.') + 1) + " = " +
                          std::to_string(first->range.lo - 1) + "\n";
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

// ---------------------------------------------------------------------------
// Every entry of the table, on one small case in which each acts
// (tests/data/every_contributor.toml). A new contributor must act there too
// (the first test says so), and then meets the balance, checkpoint and
// thread checks below without a line more.

namespace {

Scenario everyContributor() { return loadScenario(DEMIX_SOURCE_DIR "/tests/data/every_contributor.toml"); }

std::unique_ptr<Run> everyContributorRun() {
  RunOptions o;
  o.write = false;
  o.progress = false;
  return std::make_unique<Run>(everyContributor(), o);
}

// The balance: kinetic + stored + every dissipated term - work [J].
double balance(const Energies& e) {
  double d = e.fracture + e.friction + e.feFriction + e.fePlastic + e.bond;
  for (double own : e.byContributor) d += own;
  return e.kinetic + e.elastic + d - e.work;
}

// An archive that keeps every dataset in memory, by its group path.
class MemoryArchive : public StateArchive {
 public:
  std::map<std::string, std::vector<unsigned char>> data;
  bool load = false;
  bool loading() const override { return load; }
  void enter(const std::string& g) override { path_.push_back(g); }
  void leave() override { path_.pop_back(); }
  [[noreturn]] void fail(const std::string& name, const std::string& what) override {
    throw std::runtime_error(where(name.c_str()) + ": " + what);
  }
  /// The contributor's group a dataset belongs to ("model/<name>/...").
  static std::string group(const std::string& path) {
    const auto a = path.find('/'), b = path.find('/', a + 1);
    return path.substr(a + 1, b - a - 1);
  }

 protected:
  void write(const char* name, ScalarKind kind, std::size_t rows, std::size_t cols, const void* p) override {
    const std::size_t bytes = rows * cols * size(kind);
    auto& d = data[where(name)];
    d.assign(static_cast<const unsigned char*>(p), static_cast<const unsigned char*>(p) + bytes);
    shapes_[where(name)] = {rows, cols};
  }
  std::size_t rows(const char* name, ScalarKind, std::size_t) override {
    const auto it = shapes_.find(where(name));
    if (it == shapes_.end()) fail(name, "missing");
    return it->second.first;
  }
  void read(const char* name, void* p) override {
    const auto& d = data.at(where(name));
    std::memcpy(p, d.data(), d.size());
  }

 private:
  static std::size_t size(ScalarKind k) {
    return k == ScalarKind::Float64 ? 8 : k == ScalarKind::Int64 ? 8 : k == ScalarKind::Int32 ? 4 : 1;
  }
  std::string where(const char* name) const {
    std::string p;
    for (const std::string& g : path_) p += g + "/";
    return p + name;
  }
  std::vector<std::string> path_;
  std::map<std::string, std::pair<std::size_t, std::size_t>> shapes_;
};

MemoryArchive saved(Model& m) {
  MemoryArchive a;
  ArchiveGroup g(a, "model");
  m.archive(a);
  return a;
}

std::vector<double> stateOf(const Model& m) {
  std::vector<double> out;
  for (const Vec3& x : m.particles().position) out.insert(out.end(), {x.x(), x.y(), x.z()});
  for (const Vec3& x : m.fem()->nodes.position) out.insert(out.end(), {x.x(), x.y(), x.z()});
  const Energies e = m.energies();
  out.insert(out.end(), {e.kinetic, e.elastic, e.work, e.fracture, e.friction, e.feFriction, e.fePlastic, e.bond});
  out.insert(out.end(), e.byContributor.begin(), e.byContributor.end());
  return out;
}

}  // namespace

TEST(EveryContributor, EachEntryOfTheTableActsInTheSmallCase) {
  const auto run = everyContributorRun();
  for (const ForceContributor& c : forceContributors())
    EXPECT_TRUE(c.present(run->model().stores())) << c.name << ": add what it needs to tests/data/every_contributor.toml";
}

TEST(EveryContributor, TheEnergiesTheEntriesReportCloseTheBalance) {
  const auto run = everyContributorRun();
  Model& m = run->model();
  const Energies e0 = m.energies();
  const double start = balance(e0);  // the head's kinetic energy, and gravity's nothing yet
  EXPECT_GT(e0.kinetic, 70.0);  // the head: 0.395 kg at 20 m/s, 79 J, less what touch and the first step take
  m.run(900);
  const Energies e = m.energies();
  // Every entry took its part: the work went into springs and was dissipated.
  for (double term : {e.fracture, e.friction, e.feFriction, e.fePlastic, e.bond}) EXPECT_GT(term, 0.0);
  const auto table = forceContributors();
  for (std::size_t k = 0; k < table.size(); ++k)
    if (hasOwnLoss(table[k])) EXPECT_GT(e.byContributor[k], 0.0) << table[k].name;
  EXPECT_GT(e.work, 4 * start);  // the platen's work dominates (measured: 360 J against the head's 77 J)
  // 1 %: the balance of a discrete step that breaks links and opens contacts (measured: 0.07 %).
  EXPECT_NEAR(balance(e), start, 0.01 * (start + e.work)) << "kinetic " << e.kinetic << ", elastic " << e.elastic
                                                          << ", work " << e.work;
}

// The round trips go through one model: saved, stepped on, restored, stepped again.
TEST(EveryContributor, EachEntrysStateRoundTripsBitForBit) {
  const auto run = everyContributorRun();
  Model& m = run->model();
  m.run(300);
  MemoryArchive first = saved(m);
  m.run(200);
  const std::vector<double> straight = stateOf(m);
  first.load = true;
  {
    ArchiveGroup g(first, "model");
    m.archive(first);
  }
  const MemoryArchive again = saved(m);
  std::set<std::string> groups;
  for (const auto& [path, bytes] : first.data) {
    groups.insert(MemoryArchive::group(path));
    ASSERT_TRUE(again.data.count(path)) << path;
    EXPECT_TRUE(again.data.at(path) == bytes) << path << " differs after a round trip";
  }
  for (const ForceContributor& c : forceContributors())
    if (c.archive) EXPECT_TRUE(groups.count(c.name)) << c.name << " saved nothing";
  m.run(200);
  const std::vector<double> restarted = stateOf(m);
  ASSERT_EQ(straight.size(), restarted.size());
  for (std::size_t i = 0; i < straight.size(); ++i) ASSERT_EQ(straight[i], restarted[i]) << "entry " << i;
}

TEST(EveryContributor, OneAndTwoThreadsGiveTheSameBits) {
  const auto run = everyContributorRun();
  Model& m = run->model();
  MemoryArchive start = saved(m);
  start.load = true;
  test_support::expectSameBitsOnOneAndTwoThreads([&](int threads) {
    omp_set_num_threads(threads);
    ArchiveGroup g(start, "model");
    m.archive(start);
    m.run(500);
    return stateOf(m);
  });
}

namespace {
// Every dataset of a checkpoint with data, and where its bytes lie in the file.
herr_t findData(hid_t obj, const char* name, const H5O_info_t* info, void* out) {
  if (info->type != H5O_TYPE_DATASET) return 0;
  const hid_t set = H5Dopen2(obj, name, H5P_DEFAULT);
  const haddr_t address = H5Dget_offset(set);
  const hsize_t size = H5Dget_storage_size(set);
  if (address != HADDR_UNDEF && size > 0)
    static_cast<std::map<std::string, std::pair<haddr_t, hsize_t>>*>(out)->emplace(name, std::pair{address, size});
  H5Dclose(set);
  return 0;
}
}  // namespace

// A disk, a copy or a transfer that flips bytes: every dataset carries a
// checksum, and a flipped byte anywhere in one's data is refused, naming it.
TEST(EveryContributor, AFlippedByteInAnyDatasetIsRefusedNamingIt) {
  const auto run = everyContributorRun();
  Model& m = run->model();
  m.run(50);
  const fs::path file = fs::temp_directory_path() / "demix_flipped.h5";
  writeCheckpoint(file, CheckpointInfo{"test", "flip", "", "", m.steps(), m.time()}, test_support::modelArchive(m));
  std::map<std::string, std::pair<haddr_t, hsize_t>> chunks;
  {
    const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    ASSERT_GE(f, 0);
    H5Ovisit2(f, H5_INDEX_NAME, H5_ITER_INC, findData, &chunks, H5O_INFO_BASIC);
    H5Fclose(f);
  }
  std::ifstream in(file, std::ios::binary);
  const std::string good((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::set<std::string> groups;  // one dataset of each group of the model is enough to say it of all
  const fs::path bad = fs::temp_directory_path() / "demix_flipped_bad.h5";
  for (const auto& [name, where] : chunks) {
    if (name.rfind("model/", 0) != 0 || !groups.insert(MemoryArchive::group(name)).second) continue;
    std::string bytes = good;
    bytes[where.first + where.second / 2] ^= 0x5a;
    std::ofstream(bad, std::ios::binary) << bytes;
    const std::string e = test_support::errorOf([&] { readCheckpoint(bad, test_support::modelArchive(m)); });
    EXPECT_NE(e.find("/" + name + ": its checksum does not match"), std::string::npos) << name << ": " << e;
  }
  // 4 KB of zeros turned to 0xff (an idle array: the rolling moments of links that never broke).
  const auto& [at, size] = chunks.at("model/cohesive_links/rolling_moment");
  ASSERT_GE(size, 8192u);
  std::string bytes = good;
  for (std::size_t k = 0; k < 4096; ++k) bytes[at + size / 2 - 2048 + k] ^= char(0xff);
  std::ofstream(bad, std::ios::binary) << bytes;
  const std::string e = test_support::errorOf([&] { readCheckpoint(bad, test_support::modelArchive(m)); });
  EXPECT_NE(e.find("/model/cohesive_links/rolling_moment: its checksum does not match"), std::string::npos) << e;
  for (const char* g : {"particles", "cohesive_links", "contacts", "fe_internal", "bond", "damping", "platens"})
    EXPECT_TRUE(groups.count(g)) << g;
  readCheckpoint(file, test_support::modelArchive(m));  // the file as written reads back
}
