// demix run: a quasi-static virtual test on the scenario's DE sample.
#include <fmt/core.h>
#include <fmt/os.h>
#include <fmt/ranges.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <memory>
#include <numbers>
#include <optional>

#include "commands.hpp"
#include "common.hpp"
#include "demix/core/error.hpp"
#include "demix/core/interrupt.hpp"
#include "demix/core/progress.hpp"
#include "demix/coupling/fe_setup.hpp"
#include "demix/fem/fe_model.hpp"
#include "demix/io/checkpoint.hpp"
#include "demix/io/output_dir.hpp"
#include "demix/io/summary.hpp"
#include "demix/io/vtk_series.hpp"
#include "demix/solver/bond_report.hpp"
#include "demix/solver/zone_run.hpp"

namespace demix::cli {

namespace fs = std::filesystem;

namespace {

// The parameters the run used, after a calibration file replaced the scenario's.
nlohmann::json materialJson(const MicroMacroParams& m, const DemControls& c) {
  nlohmann::json j = {{"young_modulus", m.youngModulus}, {"poisson_ratio", m.poissonRatio}, {"alpha", m.alpha},
                      {"beta", m.beta},  {"gamma", m.gamma}, {"density", c.density},
                      {"interaction_range", c.interactionRange}};
  if (const auto& f = c.fracture) {
    constexpr double deg = 180 / std::numbers::pi;
    j["tensile_strength"] = f->tensileStrength;
    j["cohesion"] = f->cohesion;
    j["friction_angle"] = f->frictionAngle * deg;
    j["contact_friction_angle"] = c.contactFrictionAngle * deg;
    j["softening"] = f->softening;
    j["contact_restitution"] = c.contactRestitution;
    if (c.rolling.enabled()) {
      j["rolling_stiffness"] = c.rolling.stiffness;
      j["rolling_friction"] = c.rolling.friction;
      j["rolling_damping"] = c.rolling.damping;
    }
  }
  return j;
}

// What every run writes as it goes: series.csv, the ParaView series (when
// asked) and a progress line, all closed by finish().
class RunOutputs {
 public:
  RunOutputs(const Scenario& s, const CommonArgs& args, const DemControls& controls, std::string stage)
      : RunOutputs(OutputDir(outputDirectory(s, args), "run", args.scenario), s, controls, std::move(stage), false) {}
  /// Go on writing the outputs of a run that stopped, in its staging folder.
  RunOutputs(OutputDir resumed, const Scenario& s, const DemControls& controls, std::string stage, bool append)
      : dir(std::move(resumed)),
        csv(append ? fmt::output_file(dir.file("series.csv").string(), fmt::file::WRONLY | fmt::file::APPEND)
                   : fmt::output_file(dir.file("series.csv").string())),
        stage_(std::move(stage)) {
    if (s.output.vtk && controls.frames > 0) series_ = std::make_unique<PvdSeries>(dir.file(""), "dem");
    if (!s.fem.bonds.empty()) {
      std::vector<std::string> bars;  // in part order
      for (const auto& b : s.fem.bars)
        if (s.fem.bondLawOf(b.name) >= 0) bars.push_back(b.name);
      bond = std::make_unique<BondReport>(std::move(bars));
      profile_.open(dir.file("bar_profile.csv"), append ? std::ios::app : std::ios::trunc);
      if (!profile_) throw FileError(dir.file("bar_profile.csv").string() + ": cannot write");
    }
  }
  /// What a checkpoint keeps of the outputs: the lengths of series.csv and
  /// bar_profile.csv, the frames and the bond peaks. Loading cuts the files
  /// back to those lengths and appends.
  void archive(StateArchive& a) {
    csv.flush();
    keepLength(a, "series_bytes", dir.file("series.csv"));
    if (series_) series_->archive(a);
    if (bond) {
      profile_.flush();
      keepLength(a, "bar_profile_bytes", dir.file("bar_profile.csv"));
      bond->archive(a);
    }
  }

  std::function<void(const Model&, int)> frameHook() {
    if (!series_ && !bond) return {};
    return [this](const Model& solver, int frame) {
      if (series_)
        series_->writeFrame(solver.time(), frame, solver.particles(), solver.links(), solver.fem(), solver.bond());
      writeProfile(solver);
    };
  }
  /// bar_profile.csv at this time, once per time; the header while the file
  /// is empty (a restart may have cut it back to nothing).
  void writeProfile(const Model& solver) {
    if (!bond || solver.time() == profileTime_) return;
    profile_.flush();
    bond->writeProfile(solver, profile_, fs::file_size(dir.file("bar_profile.csv")) == 0);
    profileTime_ = solver.time();
  }
  std::function<void(long, long, double)> progressHook() {
    return [this](long step, long total, double time) {
      if (!progress_) progress_ = std::make_unique<Progress>(stage_, std::size_t(total));
      progress_->update(std::size_t(step), time);
    };
  }
  /// A line between two progress reports, where they are shown.
  void note(const std::string& line) {
    if (progress_) progress_->note(line);
  }
  void finish() {
    if (progress_) progress_->finish();
    csv.close();
    if (bond) profile_.close();
  }
  // The fragment tables at the end of a run with fracture, and their figures for summary.json.
  nlohmann::json fragmentTables(const FragmentTables& t) {
    writeFragmentsCsv(t.seed, dir.file("fragments.csv").string());
    writeFragmentsCsv(t.core, dir.file("core_fragments.csv").string());
    tables_ = true;
    return {{"core_links", kCoreLinks},
            {"core_fragments", t.core.n_fragments()},
            {"largest_core_fragments", t.core.largest(5)},
            {"peeled_off_core", t.core.peeled}};
  }
  nlohmann::json files() const {
    nlohmann::json f = {"series.csv"};
    if (tables_) f.push_back("fragments.csv"), f.push_back("core_fragments.csv");
    if (bond) f.push_back("bar_profile.csv");
    if (series_)
      for (const auto& name : series_->files()) f.push_back(name);
    if (checkpoints) f.push_back("checkpoint.h5");
    return f;
  }

  OutputDir dir;
  fmt::ostream csv;
  bool checkpoints = false;  ///< the run saves checkpoint.h5
  std::unique_ptr<BondReport> bond;  ///< with bond links

 private:
  // A file the run appends to: its length at a checkpoint, and cut back to
  // it on loading (rows written after the checkpoint, by a run that went
  // on and died).
  static void keepLength(StateArchive& a, const char* key, const fs::path& file) {
    long bytes = a.loading() ? 0 : long(fs::file_size(file));
    a.value(key, bytes);
    if (!a.loading()) return;
    std::error_code ec;
    fs::resize_file(file, std::uintmax_t(bytes), ec);
    if (ec) throw InputError(file.string() + ": cannot go on with it (" + ec.message() + ")");
  }
  std::ofstream profile_;
  double profileTime_ = -1;
  std::string stage_;
  bool tables_ = false;
  std::unique_ptr<PvdSeries> series_;
  std::unique_ptr<Progress> progress_;
};

nlohmann::json summaryHead(const Scenario& s, const CommonArgs& args, const MicroMacroParams& material,
                           const DemControls& controls) {
  return {{"command", "run"},
          {"demix_version", DEMIX_VERSION},
          {"scenario", args.scenario},
          {"title", s.title},
          {"test", loadingTestName(s.loading.test)},
          {"material", materialJson(material, controls)}};
}

// Run `body`; the outputs are closed either way. If the run goes unstable,
// keep what was good (the series so far), say why it stopped in
// summary.json, commit, and return false.
template <class Body>
bool guarded(RunOutputs& outputs, nlohmann::json& j, Body&& body) {
  OutputDir& out = outputs.dir;
  try {
    body();
  } catch (const InputError&) {
    throw;
  } catch (const FileError&) {
    throw;
  } catch (const std::runtime_error& e) {
    outputs.finish();
    j["status"] = "unstable";
    j["error"] = e.what();
    writeJson(j, out.file("summary.json").string());
    out.commit();
    fmt::print(stderr, "demix: error: {}\ndemix: output up to the last good step in {}/\n", e.what(),
               out.finalPath().string());
    return false;
  }
  outputs.finish();
  return true;
}

std::string fileText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream t;
  t << in.rdbuf();
  return t.str();
}

std::string joinedOverrides(const CommonArgs& args) {
  std::string o;
  for (const auto& x : args.overrides) o += x + "\n";
  return o;
}

// --checkpoint-every: "1e-3" (seconds of simulated time) or "500steps".
void parseCheckpointEvery(const std::string& text, LoopHooks& hooks) {
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  std::string unit = text.substr(used);
  while (!unit.empty() && unit.front() == ' ') unit.erase(unit.begin());
  if (used == 0 || !(v > 0) || !std::isfinite(v) || !(unit.empty() || unit == "s" || unit == "steps"))
    throw InputError("--checkpoint-every " + text + ": expected a positive time in seconds of simulated time "
                     "(1e-3) or a number of steps (500steps)");
  if (unit == "steps") hooks.checkpointEvery = std::max(1L, long(v));
  else hooks.checkpointEveryTime = v;
}

// What a zone run's progress line calls it: its title, cut short, else "run".
std::string stageName(const Scenario& s) {
  if (s.title.empty()) return "run";
  return s.title.size() <= 40 ? s.title : s.title.substr(0, 39) + "~";
}

// The options a restart needs to go on as the run did: its overrides and
// its checkpoints (-o is left out: the restart writes where the run would have).
std::string sameOptions(const CommonArgs& args) {
  std::string o;
  for (const auto& x : args.overrides) o += " --set '" + x + "'";
  if (!args.checkpointEvery.empty()) o += " --checkpoint-every " + args.checkpointEvery;
  return o;
}

// Where a run's time went: per step, each part of the step (Model::
// stepProfile) and the rest of the loop (samples, frames, checkpoints,
// progress); and the link updates per second. One line on stderr.
nlohmann::json stepTiming(const Model& m, double loopSeconds, std::size_t links) {
  const Model::StepProfile p = m.stepProfile();
  nlohmann::json parts = nlohmann::json::object();
  double inSteps = 0;
  std::string line;
  const double steps = double(std::max(1L, p.steps));
  for (const auto& [name, s] : p.seconds) inSteps += s;
  const double rest = std::max(0.0, loopSeconds - inSteps);
  for (const auto& [name, s] : p.seconds) {
    parts[name] = s / steps;
    if (s > 0.01 * loopSeconds) line += fmt::format(", {} {:.0f} %", name, 100 * s / loopSeconds);
  }
  parts["outputs_and_loop"] = rest / steps;
  line += fmt::format(", outputs and loop {:.0f} %", loopSeconds > 0 ? 100 * rest / loopSeconds : 0.0);
  fmt::print(stderr, "demix: {:.1f} s in the loop, {:.3g} ms a step{}\n", loopSeconds, 1e3 * loopSeconds / steps, line);
  nlohmann::json j = {{"run_seconds", loopSeconds},
                      {"steps_timed", p.steps},
                      {"seconds_per_step", parts},
                      {"link_updates_per_second", loopSeconds > 0 ? double(links) * double(p.steps) / loopSeconds : 0.0}};
  if (m.contacts()) j["contact_list_builds"] = m.contacts()->builds;  // each a serial pair search
  return j;
}

// A restart must run the scenario its checkpoint was written for.
void checkSameScenario(const CommonArgs& args, const CheckpointInfo& saved) {
  const std::string now = fileText(args.scenario);
  std::string why = scenarioDifference(saved.scenarioText, now);
  if (why.empty() && saved.overrides != joinedOverrides(args))
    why = "the --set options differ: saved [" + saved.overrides + "], now [" + joinedOverrides(args) + "]";
  if (!why.empty())
    throw InputError(args.scenario + ": not the scenario " + args.restart + " was written for; a restart needs the same "
                     "scenario and --set options:\n  " + why);
}

// [[loading.zone]] for loading.duration: reactions of every zone over time.
int runWithZones(const Scenario& s, const CommonArgs& args, const MicroMacroParams& material,
                 const DemControls& controls) {
  const bool restart = !args.restart.empty();
  LoopHooks hooks;
  if (!args.checkpointEvery.empty()) parseCheckpointEvery(args.checkpointEvery, hooks);
  CheckpointInfo saved;
  std::unique_ptr<RunOutputs> outputs;
  if (restart) {
    if (!args.output.empty())
      throw InputError("-o " + args.output + ": a restart writes where its run was going; leave -o out");
    saved = readCheckpointInfo(args.restart);
    checkSameScenario(args, saved);
    const fs::path staging = fs::absolute(args.restart).parent_path();
    OutputDir dir = OutputDir::resume(staging, saved.runId);
    std::error_code ec;
    fs::remove(dir.file("checkpoint.h5.tmp"), ec);  // a checkpoint the run did not finish writing
    outputs = std::make_unique<RunOutputs>(std::move(dir), s, controls, stageName(s), true);
    readCheckpoint(args.restart, [&](StateArchive& a) {
      ArchiveGroup g(a, "output");
      outputs->archive(a);
    });
    fmt::print(stderr, "demix: going on from {} (step {}, t = {:.6g} s)\n", args.restart, saved.step, saved.time);
  } else {
    outputs = std::make_unique<RunOutputs>(s, args, controls, stageName(s));
  }
  RunOutputs& out = *outputs;
  TetMesh mesh;
  nlohmann::json info;
  Assembly a = obtainAssembly(s, args, mesh, info);
  auto& csv = out.csv;
  if (!args.checkpointEvery.empty() || restart) {
    out.checkpoints = true;
    const fs::path file = out.dir.file("checkpoint.h5");
    CheckpointInfo head{DEMIX_VERSION, out.dir.runId(), restart ? saved.scenarioText : fileText(args.scenario),
                        joinedOverrides(args)};
    hooks.checkpoint = [&out, file, head](Model& m, const RunCounters& c) mutable {
      head.step = c.step;
      head.time = m.time();
      writeCheckpoint(file, head, [&](StateArchive& ar) {
        {
          ArchiveGroup g(ar, "model");
          m.archive(ar);
        }
        {
          ArchiveGroup g(ar, "run");
          RunCounters saved = c;  // archive() also loads, so it takes its own copy to save
          saved.archive(ar);
        }
        ArchiveGroup g(ar, "output");
        out.archive(ar);
      });
      out.note(fmt::format("demix: checkpoint saved at t = {:.6g} s (step {})", m.time(), c.step));
    };
  }
  if (restart)
    hooks.restore = [&](Model& m, RunCounters& c) {
      readCheckpoint(args.restart, [&](StateArchive& ar) {
        {
          ArchiveGroup g(ar, "model");
          m.archive(ar);
        }
        ArchiveGroup g(ar, "run");
        c.archive(ar);
      });
    };
  if (!restart) {
    csv.print("time,kinetic_energy,elastic_energy,work");
    if (controls.fracture) csv.print(",fracture_energy,friction_energy");
    for (const auto& z : s.loading.zones) csv.print(",{0}_fx,{0}_fy,{0}_fz", z.name);
    for (const auto& w : s.loading.platens) csv.print(",{0}_fx,{0}_fy,{0}_fz", w.name);
    for (const auto& d : s.fem.drives) csv.print(",{0}_fx,{0}_fy,{0}_fz", d.name);
    if (!s.fem.empty()) csv.print(",fe_kinetic_energy,fe_strain_energy,fe_plastic_energy,fe_friction_energy,bond_energy");
    for (const auto& p : s.fem.probes) {
      csv.print(",{0}_ux,{0}_uy,{0}_uz", p.name);
      if (p.at) csv.print(",{0}_axial_force,{0}_bending_moment", p.name);
      if (s.fem.isRigid(p.part)) csv.print(",{0}_fx,{0}_fy,{0}_fz", p.name);
    }
    for (const auto& p : s.output.probes) csv.print(",{0}_ux,{0}_uy,{0}_uz", p.name);
    if (out.bond) csv.print("{}", out.bond->columns());
    csv.print("\n");
  }
  std::vector<std::vector<int>> probeDes;  // per [[output.probe]], its DEs: found on the first sample
  std::vector<FeProbe> probes;  // resolved on the first sample, once the FE model exists
  hooks.sample = [&](const Model& solver, const Energies& e) {
    csv.print("{:.9g},{:.9g},{:.9g},{:.9g}", solver.time(), e.kinetic, e.elastic, e.work);
    if (controls.fracture) csv.print(",{:.9g},{:.9g}", e.fracture, e.friction);
    for (const auto& z : solver.zones()) csv.print(",{:.9g},{:.9g},{:.9g}", z.reaction.x(), z.reaction.y(), z.reaction.z());
    for (const auto& w : solver.platens()) csv.print(",{:.9g},{:.9g},{:.9g}", w.reaction.x(), w.reaction.y(), w.reaction.z());
    if (const FeModel* fe = solver.fem()) {
      for (const auto& d : fe->drives) csv.print(",{:.9g},{:.9g},{:.9g}", d.reaction.x(), d.reaction.y(), d.reaction.z());
      csv.print(",{:.9g},{:.9g},{:.9g},{:.9g},{:.9g}", e.feKinetic, e.feStrain, e.fePlastic, e.feFriction, e.bond);
      if (probes.empty() && !s.fem.probes.empty()) probes = resolveProbes(*fe, s.fem.probes);
      for (const FeProbe& p : probes) {
        const Vec3 u = p.meanDisplacement(*fe);
        csv.print(",{:.9g},{:.9g},{:.9g}", u.x(), u.y(), u.z());
        if (p.element >= 0) {
          const auto& m = fe->beams.bendingMoment[p.element];
          csv.print(",{:.9g},{:.9g}", fe->beams.axialForce[p.element], std::max(m[0], m[1]));
        }
        if (const int b = fe->parts[p.part].body; b >= 0) {  // what touches the body: its force less its weight
          const RigidBody& body = fe->bodies[b];
          const Vec3 f = body.force - body.mass * fe->gravity;
          csv.print(",{:.9g},{:.9g},{:.9g}", f.x(), f.y(), f.z());
        }
      }
    }
    const Particles& p = solver.particles();
    if (probeDes.empty())
      for (const auto& probe : s.output.probes) {
        auto& des = probeDes.emplace_back();
        for (std::size_t i = 0; i < p.size(); ++i)
          if ((p.initialPosition[i].array() >= probe.within.lo.array()).all() &&
              (p.initialPosition[i].array() <= probe.within.hi.array()).all())
            des.push_back(int(i));
        if (des.empty())
          throw InputError(args.scenario + ": output.probe '" + probe.name + "': no DE has its centre in its box");
      }
    for (const auto& des : probeDes) {
      Vec3 u = Vec3::Zero();
      for (int i : des) u += p.position[i] - p.initialPosition[i];
      u /= double(des.size());
      csv.print(",{:.9g},{:.9g},{:.9g}", u.x(), u.y(), u.z());
    }
    if (out.bond) csv.print("{}", out.bond->sample(solver));
    csv.print("\n");
  };
  hooks.frame = out.frameHook();
  hooks.progress = out.progressHook();
  hooks.note = [](const std::string& line) { fmt::print(stderr, "demix: {}\n", line); };
  nlohmann::json j = summaryHead(s, args, material, controls);
  j.update(info);
  const ZoneLoading loading = zoneLoading(s, controls);
  ZoneRunResult r;
  std::optional<ZoneModel> model;
  double loopSeconds = 0;
  try {
    if (!guarded(out, j, [&] {
          model.emplace(buildZoneModel(a, material, loading, controls, mesh.n_tets() ? &mesh : nullptr, hooks.note));
          model->model.profileSteps(true);
          const auto t0 = std::chrono::steady_clock::now();
          r = runZoneModel(*model, hooks);
          loopSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
          out.writeProfile(model->model);  // the final state
        }))
      return 4;
  } catch (const Interrupted& e) {
    if (!hooks.checkpoint) throw;
    out.finish();
    out.dir.keepForRestart();
    const fs::path file = out.dir.file("checkpoint.h5");
    fmt::print(stderr, "\ndemix: {}; the state is saved in {}\ndemix: go on with: demix run {} --restart {}{}\n",
               e.what(), file.string(), args.scenario, file.string(), sameOptions(args));
    return 128 + e.signal();
  }
  nlohmann::json zones = nlohmann::json::array();
  for (std::size_t z = 0; z < r.zoneNames.size(); ++z)
    zones.push_back({{"name", r.zoneNames[z]},
                     {"particles", r.zoneSizes[z]},
                     {"reaction", {r.reactions[z].x(), r.reactions[z].y(), r.reactions[z].z()}},
                     {"peak_reaction", r.peakReactions[z]},
                     {"force_travel", {r.travels[z].x(), r.travels[z].y(), r.travels[z].z()}}});
  nlohmann::json platens = nlohmann::json::array();
  for (const auto& w : r.platens)
    platens.push_back({{"name", w.name},
                       {"reaction", {w.reaction.x(), w.reaction.y(), w.reaction.z()}},
                       {"peak_normal_force", w.peakNormalForce}});
  nlohmann::json drives = nlohmann::json::array();
  for (const auto& d : r.drives)
    drives.push_back({{"name", d.name},
                      {"reaction", {d.reaction.x(), d.reaction.y(), d.reaction.z()}},
                      {"peak_force", d.peakForce}});
  j["status"] = "ok";
  j["result"] = {{"zones", zones},
                 {"fe_drives", drives},
                 {"fe_nodes", r.feNodes},
                 {"fe_elements", r.feElements},
                 {"fe_contacts", r.feContacts},
                 {"bond_links", r.bondLinks},
                 {"time_step_limited_by", r.timeStepLimit},
                 {"platens", platens},
                 {"broken_links", r.brokenLinks},
                 {"broken_in_shear", r.brokenInShear},
                 {"fragments", r.fragments.seed.n_fragments()},
                 {"largest_fragments", r.fragments.seed.largest(5)},
                 {"kinetic_energy", r.energies.kinetic},
                 {"elastic_energy", r.energies.elastic},
                 {"work", r.energies.work},
                 {"fracture_energy", r.energies.fracture},
                 {"friction_energy", r.energies.friction},
                 {"time_step", r.timeStep},
                 {"critical_time_step", r.criticalTimeStep},
                 {"steps", r.steps},
                 {"stopped_after_peak", r.stoppedAfterPeak},
                 {"settled_at", r.settledAt >= 0 ? nlohmann::json(r.settledAt) : nlohmann::json()},
                 {"particles", r.particles},
                 {"links", r.links}};
  if (controls.fracture) j["result"].update(out.fragmentTables(r.fragments));
  if (out.bond) j["result"]["bars"] = out.bond->summary(model->model);
  std::vector<std::string> brokenBars;
  if (const FeModel* fe = model->model.fem())
    for (const FePart& part : fe->parts) {  // what each part weighs: a drop mass is checked here
      double mass = 0;
      if (part.body >= 0) mass = fe->bodies[part.body].mass;
      else
        for (int n = part.firstNode; n < part.firstNode + part.nodeCount; ++n) mass += fe->nodes.mass[n];
      nlohmann::json entry{{"name", part.name}, {"mass", mass}};
      if (part.kind == FePart::Kind::Bar) {  // whether it broke: the test's "bars not broken"
        int broken = 0;
        double strain = 0, face = 0;
        for (int e = part.firstElement; e < part.firstElement + part.elementCount; ++e) {
          broken += fe->beams.broken[e] != 0;
          strain = std::max(strain, fe->beams.plasticStrain[e]);
          face = std::max(face, fe->beams.faceStrain[e]);
        }
        entry["broken_elements"] = broken;
        entry["largest_plastic_strain"] = strain;
        entry["largest_face_strain"] = face;
        if (broken) brokenBars.push_back(fmt::format("{} ({} element{})", part.name, broken, broken > 1 ? "s" : ""));
      }
      j["result"]["fe_parts"].push_back(entry);
    }
  for (std::size_t k = 0; k < probeDes.size(); ++k)
    j["result"]["probes"].push_back({{"name", s.output.probes[k].name}, {"particles", probeDes[k].size()}});
  j["timing"] = stepTiming(model->model, loopSeconds, r.links);
  j["files"] = out.files();
  if (s.output.plots) j["files"].push_back("reactions.png");
  writeJson(j, out.dir.file("summary.json").string());
  if (s.output.plots) runPlotScript("plot_zones.py", out.dir.file("").string());
  out.dir.commit();
  const std::string why = r.settledAt >= 0 ? fmt::format(" (settled at {:g} s: loading.settle)", r.settledAt)
                          : r.stoppedAfterPeak ? " (" + s.loading.stopForce + " fell below loading.stop_after_peak of its peak)"
                                               : "";
  if (!brokenBars.empty())
    fmt::print(stderr, "demix: bars broken (axis past the material's failure_strain, or face past its "
               "bend_failure_strain): {}\n", fmt::join(brokenBars, ", "));
  fmt::print(stderr, "demix: {} steps{}; results in {}/\n", r.steps, why, out.dir.finalPath().string());
  return 0;
}

}  // namespace

int run(const CommonArgs& args) {
  Scenario s = scenarioOf(args);
  // Check every parameter before any long work.
  MicroMacroParams material = materialParams(s);
  DemControls controls = demControls(s);
  if (s.loading.test == LoadingTest::Zones) return runWithZones(s, args, material, controls);
  if (!args.checkpointEvery.empty() || !args.restart.empty())
    throw InputError(args.scenario + ": --checkpoint-every and --restart are for zone runs ([[loading.zone]], FE parts); "
                     "loading.test = \"" + std::string(loadingTestName(s.loading.test)) + "\" runs are short lab tests without checkpoints");
  LabTestSpec spec = labTestSpec(s);
  RunOutputs out(s, args, controls, loadingTestName(s.loading.test));
  TetMesh mesh;
  nlohmann::json info;
  Assembly a = obtainAssembly(s, args, mesh, info);

  auto& csv = out.csv;
  const bool fracture = controls.fracture.has_value();
  csv.print("time,nominal_strain,stress,kinetic_energy,elastic_energy,work,kinetic_to_elastic{}\n",
            fracture ? ",fracture_energy,friction_energy" : "");
  LabObserver obs;
  obs.sample = [&](const Model& solver, const LabSample& x) {
    csv.print("{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.6g}", solver.time(), x.nominalStrain, x.stress,
              x.energy.kinetic, x.energy.elastic, x.energy.work,
              x.energy.elastic > 0 ? x.energy.kinetic / x.energy.elastic : 0.0);
    if (fracture) csv.print(",{:.9g},{:.9g}", x.energy.fracture, x.energy.friction);
    csv.print("\n");
  };
  obs.frame = out.frameHook();
  obs.progress = out.progressHook();

  nlohmann::json j = summaryHead(s, args, material, controls);
  j.update(info);
  auto t0 = std::chrono::steady_clock::now();
  LabTestResult r;
  if (!guarded(out, j, [&] { r = runLabTest(a, material, spec, controls, obs); })) return 4;
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  j["status"] = "ok";
  j["result"] = toJson(r);
  if (controls.fracture) j["result"].update(out.fragmentTables(r.fragments));
  if (spec.kind == LabTestSpec::Kind::Uniaxial && r.moduliAt != LabTestResult::ModuliAt::Nowhere)
    j["result"]["shear_modulus_from_e_nu"] = r.youngModulus / (2 * (1 + r.poissonRatio));
  j["timing"]["run_seconds"] = wall;
  j["timing"]["link_updates_per_second"] = wall > 0 ? double(r.links) * double(r.steps) / wall : 0.0;
  j["files"] = out.files();
  if (s.output.plots) j["files"].push_back("curves.png");
  writeJson(j, out.dir.file("summary.json").string());
  if (s.output.plots) runPlotScript("plot_run.py", out.dir.file("").string());
  out.dir.commit();
  if (controls.fracture) {
    fmt::print(stderr, "demix: peak stress {:.4g} Pa at a strain of {:.3g}; {} broken links, {} fragment(s) ({} steps "
               "of {:.3g} s, {:.1f} s)\n",
               r.peakStress, r.strainAtPeak, r.brokenLinks, r.fragments.seed.n_fragments(), r.steps, r.timeStep, wall);
    if (r.moduliAt == LabTestResult::ModuliAt::ElasticWindow)
      fmt::print(stderr, "demix: E = {:.4g} Pa, nu = {:.4f} up to {:.0f} % of the peak (a strain of {:.3g})\n",
                 r.youngModulus, r.poissonRatio, 100 * kElasticWindowShare, r.windowStrain);
  }
  else if (spec.kind == LabTestSpec::Kind::Uniaxial)
    fmt::print(stderr, "demix: E = {:.4g} Pa, nu = {:.4f}, kinetic/elastic = {:.2e} ({} steps of {:.3g} s, {:.1f} s)\n",
               r.youngModulus, r.poissonRatio, r.kineticToElastic, r.steps, r.timeStep, wall);
  else
    fmt::print(stderr, "demix: G = {:.4g} Pa, kinetic/elastic = {:.2e} ({} steps of {:.3g} s, {:.1f} s)\n",
               r.shearModulus, r.kineticToElastic, r.steps, r.timeStep, wall);
  fmt::print(stderr, "demix: results in {}/\n", out.dir.finalPath().string());
  return 0;
}

}  // namespace demix::cli
