#include "demix/parallel/communicator.hpp"
#include "demix/solver/zone_run.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <optional>
#include <sstream>

#include <fmt/format.h>

#include "demix/analysis/fragments.hpp"
#include "demix/core/error.hpp"
#include "demix/coupling/fe_contact.hpp"
#include "demix/coupling/bond_links.hpp"
#include "demix/coupling/fe_setup.hpp"

namespace demix {

namespace {
// |force| of the FE drive, zone or platen called `name`, read at each call.
std::function<double()> watchedForce(const Model& solver, const std::string& name) {
  if (const FeModel* fe = solver.fem())
    for (std::size_t k = 0; k < fe->drives.size(); ++k)
      if (fe->drives[k].name == name) return [fe, k] { return fe->drives[k].reaction.norm(); };
  for (std::size_t k = 0; k < solver.zones().size(); ++k)
    if (solver.zones()[k].name == name) return [&solver, k] { return solver.zones()[k].reaction.norm(); };
  for (std::size_t k = 0; k < solver.platens().size(); ++k)
    if (solver.platens()[k].name == name) return [&solver, k] { return solver.platens()[k].reaction.norm(); };
  throw InputError("loading.stop_force: no FE drive, zone or platen is named \"" + name + "\"");
}

// The probes [loading.settle] watches, in its order.
std::vector<FeProbe> settleProbes(const Model& solver, const ZoneLoading& L) {
  if (!solver.fem()) throw InputError("loading.settle watches FE probes, and this run has no FE parts");
  std::vector<FeProbeSpec> specs;
  for (const std::string& name : L.settle.probes) {
    const auto p = std::find_if(L.fem.probes.begin(), L.fem.probes.end(), [&](const auto& q) { return q.name == name; });
    if (p == L.fem.probes.end()) throw InputError("loading.settle.probes: no [[fem.probe]] is named \"" + name + "\"");
    specs.push_back(*p);
  }
  return resolveProbes(*solver.fem(), specs);
}
}  // namespace

ZoneModel buildZoneModel(const Assembly& sample, const MicroMacroParams& material, const ZoneLoading& L,
                         const DemControls& c, const TetMesh* mesh, const std::function<void(const std::string&)>& note) {
  if (!(L.duration > 0)) throw InputError("loading.duration must be positive for zone loading");
  DemSetup setup = prepareDem(sample, material, c);
  std::vector<Zone> zones;
  for (const auto& s : L.zones) zones.push_back(makeZone(s, setup.particles, mesh));
  std::optional<FeModel> fe;
  ZoneRunResult r;
  if (!L.fem.empty()) {
    fe = buildFem(L.fem, setup.particles, L.gravity);
    fe->checkDrives();
    resolveProbes(*fe, L.fem.probes);  // bad probes fail now, not at the first sample
    r.feNodes = fe->nodes.size();
    r.feElements = fe->beams.size() + fe->solids.size();
  }
  for (const auto& z : zones) {
    r.zoneNames.push_back(z.name);
    r.zoneSizes.push_back(z.members.size());
  }
  r.particles = setup.particles.size();
  r.links = setup.links.size();
  Model solver(std::move(setup.particles), std::move(setup.links), std::move(zones));
  if (setup.contacts) solver.enableContacts(*setup.contacts);
  for (const auto& w : L.platens) solver.addPlaten(w, material);
  solver.setGravity(L.gravity);
  if (fe) solver.attachFem(std::move(*fe), material, std::tan(L.feFrictionAngle));
  if (!L.fem.bonds.empty()) {
    std::vector<BondParams> laws;
    for (const FeBondSpec& spec : L.fem.bonds) laws.push_back(bondParams(spec));
    solver.attachBond(laws);
  }
  if (const BondLinks* b = solver.bond()) r.bondLinks = b->size();
  solver.configure(c.contributorKeys);
  const TimeStepChoice step = solver.decideTimeStep(c.timeStep, c.timeStepSafety, c.timeStepBound);
  solver.distribute(Communicator::world(), c.rebalanceAbove);
  r.timeStep = step.timeStep;
  r.timeStepLimit = step.critical.limitedBy;
  r.criticalTimeStep = step.critical.step;
  r.steps = std::max(1L, long(std::ceil(L.duration / r.timeStep)));
  if (L.settle.window > 0) {
    settleProbes(solver, L);  // bad names fail now
    const double every = double(std::max(1L, r.steps / std::max(1, c.samples))) * r.timeStep;
    if (L.settle.window < 4 * every)
      throw InputError(fmt::format("loading.settle.window = {:g} s holds fewer than 4 samples (one every {:g} s): "
                                   "raise output.samples to at least {}",
                                   L.settle.window, every, long(std::ceil(4 * L.duration / L.settle.window))));
  }
  if (note) {
    std::ostringstream line;
    line << "time step " << r.timeStep << " s (" << (step.given ? "given" : "limited by " + r.timeStepLimit)
         << "), " << r.steps << " steps";
    note(line.str());
  }
  const Energies start = solver.energies();  // moving FE parts (an impactor) bring energy of their own
  return ZoneModel{std::move(solver), std::move(r), start.kinetic + start.elastic, L, c, {}};
}

ZoneRunResult runZones(const Assembly& sample, const MicroMacroParams& material, const ZoneLoading& loading,
                       const DemControls& controls, const TetMesh* mesh, const LoopHooks& hooks) {
  ZoneModel z = buildZoneModel(sample, material, loading, controls, mesh, hooks.note);
  return runZoneModel(z, hooks);
}

ZoneRun::ZoneRun(ZoneModel& z, LoopHooks hooks) : z_(z), hooks_(std::move(hooks)), r_(z.result) {
  Model& solver = z.model;
  const ZoneLoading& L = z.loading;
  const DemControls& c = z.controls;
  if (hooks_.restore) hooks_.restore(solver, counters_);
  LoopHooks h = hooks_;
  if (L.stopAfterPeak > 0) {
    const auto force = watchedForce(solver, L.stopForce);
    const int hold = std::max(3, c.samples / 50);
    h.stop = [this, force, hold, other = hooks_.stop] {
      const ZoneLoading& L = z_.loading;
      const double f = force();
      double& peak = counters_.stopPeak;
      peak = std::max(peak, f);
      counters_.stopBelow = peak > L.stopAbove && f < L.stopAfterPeak * peak ? counters_.stopBelow + 1 : 0;
      r_.stoppedAfterPeak = counters_.stopBelow >= hold;
      return r_.stoppedAfterPeak || (other && other());
    };
  }
  if (L.settle.window > 0) {
    const std::vector<FeProbe> watched = settleProbes(solver, L);
    std::vector<Vec3> u(watched.size());
    h.stop = [this, watched, u, before = h.stop]() mutable {
      const ZoneLoading& L = z_.loading;
      const Model& solver = z_.model;
      for (std::size_t k = 0; k < watched.size(); ++k) u[k] = watched[k].meanDisplacement(*solver.fem());
      const bool settled = settledOver(counters_.settleHistory, solver.time(), u, L.settle.window, L.settle.travel,
                                       L.settle.components);
      if (settled) r_.settledAt = solver.time();
      const bool other = before && before();  // its own state goes on either way
      return settled || other;
    };
  }
  recent_.assign(solver.zones().size(), TrailingMean<Vec3>(std::size_t(c.samples / 10), Vec3::Zero()));
  h.sample = [this, sample = hooks_.sample](const Model& m, const Energies& e) {
    for (std::size_t q = 0; q < recent_.size(); ++q) recent_[q].add(m.zones()[q].reaction);
    if (sample) sample(m, e);
  };
  h.recheckStep = c.timeStepBound == TimeStepBound::Spectral;
  loop_ = std::make_unique<TimeLoop>(solver, r_.steps, c.samples, c.frames, std::move(h), z.initialEnergy, &counters_);
}

ZoneRun::~ZoneRun() = default;

long ZoneRun::advance(long n) { return loop_->advance(n); }
bool ZoneRun::done() const { return loop_->done(); }
long ZoneRun::totalSteps() const { return loop_->total(); }
const ThreadTuner& ZoneRun::threads() const { return loop_->threads(); }

ZoneRunResult ZoneRun::finish() {
  Model& solver = z_.model;
  solver.synchronise(true);
  ZoneRunResult r = r_;
  r.steps = loop_->step();
  r.leastCriticalTimeStep = loop_->leastCriticalStep();
  for (const auto& q : recent_) r.meanReactionsAtEnd.push_back(q.mean().norm());
  if (hooks_.checkpoint) hooks_.checkpoint(solver, counters_);  // the final state
  if (const FeModel* m = solver.fem()) {
    for (const NodeDrive& d : m->drives) r.drives.push_back({d.name, d.reaction, d.peakForce});
    r.feContacts = solver.activeFeContacts();
  }
  for (const auto& z : solver.zones()) {
    r.reactions.push_back(z.reaction);
    r.peakReactions.push_back(z.peakReaction);
    r.travels.push_back(z.travel);
  }
  for (const auto& w : solver.platens()) {
    Platen light = w;  // without the per-DE arrays
    light.stiffness.clear();
    light.shear.clear();
    light.force.clear();
    r.platens.push_back(std::move(light));
  }
  r.energies = solver.energies();
  if (solver.links().canBreak()) {
    r.brokenLinks = solver.links().fracture.n_broken();
    r.brokenInShear = solver.links().fracture.n_broken(kBrokenInShear);
    r.fragments = fragmentTables(solver.links(), solver.particles());
  }
  return r;
}

ZoneRunResult runZoneModel(ZoneModel& z, const LoopHooks& hooks) {
  ZoneRun run(z, hooks);
  run.advance(run.totalSteps());
  return run.finish();
}

}  // namespace demix
