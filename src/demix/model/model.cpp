#include "demix/model/model.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "demix/core/error.hpp"
#include "demix/coupling/bond_links.hpp"
#include "demix/coupling/fe_contact.hpp"
#include "demix/fem/bar_contact.hpp"
#include "demix/fem/fe_model.hpp"
#include "demix/model/deterministic_sum.hpp"
#include "demix/model/spectral_step.hpp"
#include "demix/parallel/communicator.hpp"
#include "demix/parallel/decomposition.hpp"

namespace demix {

Stores::Stores() = default;
Stores::~Stores() = default;
Stores::Stores(Stores&&) noexcept = default;
Stores& Stores::operator=(Stores&&) noexcept = default;

Model::Model(Particles particles, CohesiveLinks links, std::vector<Zone> zones) {
  s_.particles = std::move(particles);
  s_.links = std::move(links);
  s_.zones = std::move(zones);
  s_.zoneOf.assign(s_.particles.size(), -1);
  for (std::size_t z = 0; z < s_.zones.size(); ++z)
    for (int i : s_.zones[z].members)
      if (s_.zoneOf[i] < 0) s_.zoneOf[i] = int(z);
  s_.zoneRate.assign(s_.zones.size(), 0.0);
}

Model::~Model() = default;
Model::Model(Model&&) noexcept = default;
Model& Model::operator=(Model&&) noexcept = default;

void Model::attachFem(FeModel fe, const MicroMacroParams& m, double tanFriction) {
  const Particles& p = s_.particles;
  s_.fe = std::make_unique<FeModel>(std::move(fe));
  FeContactParams c;
  c.stiffness.resize(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) c.stiffness[i] = linkStiffness(m, p.radius[i], p.radius[i], p.radius[i]).normal;
  const LinkStiffness unit = linkStiffness(m, 1, 1, 1);
  c.shearRatio = unit.shear / unit.normal;
  c.tanFriction = tanFriction;
  s_.feContact = std::make_unique<FeContact>(*s_.fe, p, std::move(c));
  auto bars = std::make_unique<BarContact>(*s_.fe, tanFriction);
  if (bars->present()) s_.barContact = std::move(bars);
}

void Model::attachBond(const std::vector<BondParams>& laws) {
  if (!s_.fe) throw InputError("bond links need FE bars: attach the FE model first");
  s_.bond = std::make_unique<BondLinks>(createBondLinks(*s_.fe, s_.particles, laws));
  if (s_.feContact) s_.feContact->setBond(*s_.bond);
}

void Model::enableContacts(const ContactParams& params) {
  s_.contacts.emplace();
  s_.contacts->params = params;
  updateContactList(*s_.contacts, s_.particles, s_.links, true);
}

void Model::addPlaten(Platen w, const MicroMacroParams& m) {
  const Particles& p = s_.particles;
  w.normal.normalize();
  double nearest = 1e300, rmax = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    nearest = std::min(nearest, (p.position[i] - w.point).dot(w.normal) - p.radius[i]);
    rmax = std::max(rmax, p.radius[i]);
  }
  if (w.touch) w.point += nearest * w.normal;  // the outermost DE just touches the plane
  else if (nearest < -rmax)
    throw InputError("loading.platen '" + w.name + "' cuts " + std::to_string(-nearest) +
                     " m into the sample: its normal must point towards the sample, and its point lie on its surface "
                     "(or set touch = true)");
  else if (nearest > 0.5 * rmax)
    throw InputError("loading.platen '" + w.name + "' touches no DE: the nearest is " + std::to_string(nearest) +
                     " m away from its plane; place the platen on the sample");
  w.stiffness.resize(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) w.stiffness[i] = linkStiffness(m, p.radius[i], p.radius[i], p.radius[i]).normal;
  const LinkStiffness unit = linkStiffness(m, 1, 1, 1);  // K_S / K_N of Eq. (1) is the same for every pair
  w.shearStiffnessRatio = unit.shear / unit.normal;
  w.shear.assign(p.size(), Vec3::Zero());
  w.force.assign(p.size(), Vec3::Zero());
  w.frictionWork.assign(p.size(), 0.0);
  s_.platens.push_back(std::move(w));
}

CriticalStep Model::criticalStep(TimeStepBound bound) const {
  CriticalStep least;
  std::vector<const ForceContributor*> springs;  // those in the spectrum
  for (const ForceContributor& c : forceContributors()) {
    if (!c.present(s_)) continue;
    if (bound == TimeStepBound::Spectral && c.stiffness) {
      springs.push_back(&c);  // its own bound on the DEs is what the spectrum replaces
      continue;
    }
    if (c.criticalStep)
      if (CriticalStep b = c.criticalStep(s_); b.step < least.step) least = b;
  }
  if (springs.empty()) return least;
  const SpectrumEstimate e =
      largestEigenvalue(s_.particles.mass, s_.particles.inertia, [&](const DeMotion& u, DeMotion& ku) {
        for (const ForceContributor* c : springs) c->stiffness(s_, u, ku);
      });
  if (!(e.omega2 > 0)) return least;
  // A rolling dashpot beside its spring shortens the central difference's
  // stable step by sqrt(1 + zeta^2) - zeta (on the safe side: for all modes).
  const CohesiveLinks& l = s_.links;
  double zeta = l.canBreak() && l.fracture.rolling.enabled() ? l.fracture.rolling.damping : 0.0;
  if (s_.contacts && s_.contacts->rollingDamped()) zeta = std::max(zeta, s_.contacts->params.rolling.damping);
  const double step = (std::sqrt(1 + zeta * zeta) - zeta) * 2 / std::sqrt(e.omega2);
  if (step < least.step) least = {step, "the DEs' springs (largest eigenfrequency)"};
  return least;
}

TimeStepChoice Model::decideTimeStep(double given, double safety, TimeStepBound bound) {
  if (!(safety > 0 && safety <= 1))
    throw InputError("dem.time_step_safety must lie in (0, 1], got " + std::to_string(safety));
  TimeStepChoice choice;
  choice.critical = criticalStep(bound);
  if (given > 0) {
    if (given > choice.critical.step) {
      std::ostringstream m;
      m << "dem.time_step = " << given << " s is above the critical step of " << choice.critical.limitedBy << ", "
        << choice.critical.step << " s: the run would go unstable; leave dem.time_step out (safety x critical)";
      throw InputError(m.str());
    }
    choice.timeStep = given;
    choice.given = true;
  } else {
    if (!std::isfinite(choice.critical.step) || !(choice.critical.step > 0))
      throw InputError("no stable time step follows from the model (no links, no FE parts): give dem.time_step");
    choice.timeStep = safety * choice.critical.step;
  }
  s_.clock.timeStep = choice.timeStep;
  return choice;
}

namespace {
// f(begin, end) in parallel over the DEs this process owns: blocks of 512
// (spread over processes, runs of owned DEs cut at 512: Decomposition::blocks).
template <class F>
void forEachBlock(const Decomposition* parts, std::size_t n, F&& f) {
  if (parts) {
    const auto& blocks = parts->blocks;
    const auto nb = std::ptrdiff_t(blocks.size());
#pragma omp parallel for schedule(static)
    for (std::ptrdiff_t k = 0; k < nb; ++k) f(blocks[k][0], blocks[k][1]);
    return;
  }
  constexpr std::size_t kBlock = 512;
  const auto nb = std::ptrdiff_t((n + kBlock - 1) / kBlock);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t k = 0; k < nb; ++k) f(std::size_t(k) * kBlock, std::min(n, std::size_t(k + 1) * kBlock));
}
}  // namespace

// Every contributor's forces on each DE, summed in table order, block by
// block; the blocks are fixed, so the sums do not depend on the threads.
void Model::gatherForces() {
  const auto contributors = forceContributors();
  Vec3* F = s_.particles.force.data();
  Vec3* T = s_.particles.torque.data();
  auto block = [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) F[i].setZero(), T[i].setZero();
    for (const ForceContributor& c : contributors)
      if (c.gather && c.present(s_)) c.gather(s_, b, e, F, T);
  };
  forEachBlock(parts_.get(), s_.particles.size(), block);
}

// The zones' sums of the step, exact, merged over the processes: the
// reactions (forces at t) and the work of the imposed components.
void Model::sumZoneForces() {
  const std::size_t nz = s_.zones.size();
  if (nz == 0) return;
  zoneSums_.assign(4 * nz, ExactSum());
  const Particles& p = s_.particles;
  const double dt = s_.clock.timeStep;
  for (std::size_t z = 0; z < nz; ++z) {
    const Zone& zone = s_.zones[z];
    ExactSum* sum = &zoneSums_[4 * z];
    for (int i : zone.members) {
      if (s_.zoneOf[i] != int(z) || !counts(s_, std::size_t(i))) continue;
      for (int a = 0; a < 3; ++a) sum[a].add(p.force[i][a]);
      const Vec3 v = zone.motionOf(p.initialPosition[i]) * s_.zoneRate[z];
      for (int a = 0; a < 3; ++a)
        if (!zone.driven[a] && zone.imposed[a]) sum[3].add(-p.force[i][a] * v[a] * dt);
    }
  }
  if (parts_) parts_->comm->sum(zoneSums_.data(), zoneSums_.size());
}

void Model::prepareZones() {
  const double t = s_.clock.time, dt = s_.clock.timeStep;
  for (std::size_t z = 0; z < s_.zones.size(); ++z) {
    Zone& zone = s_.zones[z];
    s_.zoneRate[z] = (zone.profile(t + dt) - zone.profile(t)) / dt;
    for (int a = 0; a < 3; ++a)
      zone.driven[a] = zone.forceControlled[a] && (!zone.imposed[a] || t < zone.forceUntil);
  }
  sumZoneForces();
  for (std::size_t z = 0; z < s_.zones.size(); ++z) {
    Zone& zone = s_.zones[z];
    if (!(zone.driven[0] || zone.driven[1] || zone.driven[2]) || !(zone.mass > 0)) continue;
    // Force control: the zone as one rigid body, v(t + dt/2) = v(t - dt/2) +
    // dt (load + forces of the sample on it at t) / mass.
    const Vec3 r(zoneSums_[4 * z].value(), zoneSums_[4 * z + 1].value(), zoneSums_[4 * z + 2].value());
    for (int a = 0; a < 3; ++a) {
      if (!zone.driven[a]) continue;
      double& v = zone.rigidVelocity[a];
      v += dt * (zone.force[a] * zone.forceProfile(t) + r[a]) / zone.mass;
      // An actuator's end stop: the travel stays within +- stroke, and the
      // zone stops dead there (an inelastic stop) until the load turns back.
      if (zone.stroke > 0) v = (std::clamp(zone.travel[a] + dt * v, -zone.stroke, zone.stroke) - zone.travel[a]) / dt;
      zone.travel[a] += dt * v;
    }
  }
}

// Advance each particle: free components by Newton, imposed ones by their zone.
void Model::integrate() {
  Particles& p = s_.particles;
  const double dt = s_.clock.timeStep;
  auto one = [&](std::size_t i) {
    Vec3& v = p.velocity[i];
    v += (dt / p.mass[i]) * p.force[i];
    if (const int z = s_.zoneOf[i]; z >= 0) {
      const Zone& zone = s_.zones[z];
      const Vec3 imposed = zone.motionOf(p.initialPosition[i]) * s_.zoneRate[z];
      for (int a = 0; a < 3; ++a) {
        if (zone.driven[a]) v[a] = zone.rigidVelocity[a];
        else if (zone.imposed[a]) v[a] = imposed[a];
      }
    }
    p.angularVelocity[i] += (dt / p.inertia[i]) * p.torque[i];
    p.position[i] += dt * v;
  };
  forEachBlock(parts_.get(), p.size(), [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) one(i);
  });
}

// What holds each zone on its path acts on the sample with minus the link
// forces on its particles; its power over the step is the zones' work.
void Model::updateReactions() {
  const double t = s_.clock.time, dt = s_.clock.timeStep;
  for (std::size_t z = 0; z < s_.zones.size(); ++z) {
    Zone& zone = s_.zones[z];
    const ExactSum* sum = &zoneSums_[4 * z];
    const Vec3 r(sum[0].value(), sum[1].value(), sum[2].value());
    const Vec3 rigid = zone.rigidVelocity;  // what the force-controlled components moved with this step
    s_.work += sum[3].value();
    zone.reaction = -r;
    zone.peakReaction = std::max(zone.peakReaction, r.norm());
    for (int a = 0; a < 3; ++a)
      if (zone.driven[a]) s_.work += zone.force[a] * zone.forceProfile(t) * rigid[a] * dt;
  }
}

void Model::step() {
  if (!(s_.clock.timeStep > 0)) throw std::logic_error("Model::step before decideTimeStep");
  using Clock = std::chrono::steady_clock;
  const auto contributors = forceContributors();
  Clock::time_point mark = profiling_ ? Clock::now() : Clock::time_point{};
  auto lap = [&](std::size_t part) {  // the time since the last lap, to `part`
    if (!profiling_) return;
    const Clock::time_point now = Clock::now();
    profile_[part] += std::chrono::duration<double>(now - mark).count();
    mark = now;
  };
  const std::size_t nc = contributors.size();
  if (parts_) {
    // Out of balance (fragments flown, contacts gathered under an
    // impactor): the model spread anew by its present work.
    if (updateContacts(s_, *parts_) && parts_->imbalance > rebalanceAbove_) {
      asOneProcess([] {});
      ++rebalances_;
    }
    lap(nc + 3);
  }
  for (std::size_t k = 0; k < contributors.size(); ++k)
    if (contributors[k].present(s_)) {
      contributors[k].compute(s_);
      lap(k);
    }
  gatherForces();
  lap(nc);
  prepareZones();
  integrate();
  lap(nc + 1);
  if (s_.fe) s_.fe->integrate(s_.clock.time, s_.clock.timeStep);
  updateReactions();
  lap(nc + 2);
  if (parts_) {
    exchangeHalo(s_, *parts_);
    lap(nc + 4);
  }
  s_.clock.time += s_.clock.timeStep;
  ++s_.clock.steps;
  profiledSteps_ += profiling_;
}

void Model::profileSteps(bool on) {
  profiling_ = on;
  if (profile_.empty()) profile_.assign(forceContributors().size() + 5, 0.0);
}

Model::StepProfile Model::stepProfile() const {
  StepProfile p;
  p.steps = profiledSteps_;
  if (profile_.empty()) return p;
  const auto contributors = forceContributors();
  for (std::size_t k = 0; k < contributors.size(); ++k)
    if (contributors[k].present(s_)) p.seconds.emplace_back(contributors[k].name, profile_[k]);
  const char* rest[] = {"gather", "integrate", "fe_integrate", "contact_exchange", "halo"};
  for (std::size_t k = 0; k < 5; ++k)
    if (k < 2 || (k == 2 && s_.fe) || (k > 2 && parts_)) p.seconds.emplace_back(rest[k], profile_[contributors.size() + k]);
  return p;
}

double& Energies::term(Loss loss) {
  switch (loss) {
    case Loss::Fracture: return fracture;
    case Loss::Friction: return friction;
    case Loss::FeFriction: return feFriction;
    case Loss::FePlastic: return fePlastic;
    case Loss::Bond: return bond;
    case Loss::Own: break;
  }
  throw std::logic_error("Energies::term: a contributor's own term is byContributor");
}

Energies Model::energies() const {
  const Particles& p = s_.particles;
  // Every term an exact sum over what this process counts, merged over the
  // processes at once: kinetic, elastic, gravity's work, then the Losses, then
  // each contributor's own.
  enum : std::size_t { kKinetic, kElastic, kGravity, kFeContact, kLosses };
  constexpr std::size_t kOwn = kLosses + std::size_t(Loss::Own);
  std::array<ExactSum, kOwn + kMaxContributors> sum;
  // A zone's DEs move as imposed in its imposed (or force-driven)
  // components: that kinetic energy belongs to the loading device, not to
  // the sample's balance with the zones' work. Their free components and
  // their spin obey Newton like any DE's, and count.
  sum[kKinetic] = exactSum(p.size(), [&](std::size_t i) {
    if (!counts(s_, i)) return 0.0;
    const double spin = 0.5 * p.inertia[i] * p.angularVelocity[i].squaredNorm();
    const int z = s_.zoneOf[i];
    if (z < 0) return 0.5 * p.mass[i] * p.velocity[i].squaredNorm() + spin;
    const Zone& zone = s_.zones[z];
    double free = 0;
    for (int a = 0; a < 3; ++a)
      if (!zone.imposed[a] && !zone.driven[a]) free += p.velocity[i][a] * p.velocity[i][a];
    return 0.5 * p.mass[i] * free + spin;
  });
  const auto contributors = forceContributors();
  for (std::size_t k = 0; k < contributors.size(); ++k) {
    const ForceContributor& c = contributors[k];
    if (!c.present(s_)) continue;
    if (c.energy) sum[kElastic] += c.energy(s_);
    for (const Dissipation& d : c.dissipates)
      sum[d.into == Loss::Own ? kOwn + k : kLosses + std::size_t(d.into)] += d.joules(s_);
  }
  if (s_.gravity.squaredNorm() > 0)  // the work of constant gravity: its potential energy lost
    sum[kGravity] = exactSum(p.size(), [&](std::size_t i) {
      return counts(s_, i) ? p.mass[i] * s_.gravity.dot(p.position[i] - p.initialPosition[i]) : 0.0;
    });
  if (s_.feContact) sum[kFeContact] = s_.feContact->energySum();
  if (s_.barContact && s_.countsShared) sum[kFeContact] += s_.barContact->energy();
  if (parts_) parts_->comm->sum(sum.data(), sum.size());
  Energies e;
  e.kinetic = sum[kKinetic].value();
  e.elastic = sum[kElastic].value();
  e.work = s_.work + sum[kGravity].value();
  for (Loss loss : {Loss::Fracture, Loss::Friction, Loss::FeFriction, Loss::FePlastic, Loss::Bond})
    e.term(loss) = sum[kLosses + std::size_t(loss)].value();
  for (std::size_t k = 0; k < kMaxContributors; ++k) e.byContributor[k] = sum[kOwn + k].value();
  if (s_.fe) {
    const FeEnergies f = s_.fe->energies();
    e.feKinetic = f.kinetic;
    e.feStrain = f.strain + sum[kFeContact].value();
    e.kinetic += f.kinetic;
    e.work += f.work;
  }
  return e;
}

void Model::distribute(const Communicator& comm, double rebalanceAbove) {
  if (!comm.several() || parts_) return;
  rebalanceAbove_ = rebalanceAbove;
  parts_ = decompose(s_, comm);
  s_.comm = &comm;
  if (s_.feContact) s_.feContact->keepOwned(s_.owned, s_.countsShared);
  gatherLinks(s_, *parts_);  // links() is the whole model's from the start
}

void Model::asOneProcess(const std::function<void()>& f) {
  if (!parts_) return f();
  const Communicator& comm = *parts_->comm;
  const long bytes = parts_->haloBytes, messages = parts_->haloMessages;
  const double imbalance = parts_->imbalance;
  gatherWhole(s_, *parts_);
  parts_.reset();
  f();
  distribute(comm, rebalanceAbove_);
  parts_->haloBytes += bytes;
  parts_->haloMessages += messages;
  parts_->imbalance = imbalance;
}

std::size_t Model::activeFeContacts() const {
  if (!s_.feContact) return 0;
  ExactSum n(double(s_.feContact->active()));
  if (parts_) parts_->comm->sum(&n, 1);
  return std::size_t(n.value());
}

void Model::synchronise(bool links) {
  if (!parts_) return;
  gatherParticles(s_, *parts_);
  if (s_.bond) gatherBond(s_, *parts_);
  if (links) gatherLinks(s_, *parts_);
}

void Model::synchronise(const StateNeeded& needed) {
  if (!parts_) return;
  if (!needed.des.empty()) gatherPositions(s_, *parts_, needed.des);
  if (needed.bondLinks && s_.bond) gatherBond(s_, *parts_);
}

const CohesiveLinks& Model::links() const { return parts_ ? parts_->whole : s_.links; }

void Model::configure(const ContributorKeys& keys) {
  for (const ForceContributor& c : forceContributors())
    if (c.attach) c.attach(s_, keys);
}

void Model::archive(StateArchive& a) {
  {
    ArchiveGroup g(a, "clock");
    a.value("time_step", s_.clock.timeStep);
    a.value("time", s_.clock.time);
    a.value("steps", s_.clock.steps);
    a.value("work", s_.work);
  }
  {
    ArchiveGroup g(a, "particles");
    Particles& p = s_.particles;
    a.expectSize("count", p.size());
    a.array("position", p.position);
    a.constant("initial_position", p.initialPosition);
    a.array("velocity", p.velocity);
    a.array("angular_velocity", p.angularVelocity);
    a.array("force", p.force);
    a.array("torque", p.torque);
    a.constant("radius", p.radius);
    a.constant("mass", p.mass);
    a.constant("inertia", p.inertia);
    a.constant("group", p.group);
  }
  {
    ArchiveGroup g(a, "zones");
    a.expectSize("count", s_.zones.size());
    for (std::size_t z = 0; z < s_.zones.size(); ++z) {
      ArchiveGroup gz(a, std::to_string(z));
      Zone& zone = s_.zones[z];
      a.expectSize("members", zone.members.size());
      a.value("rigid_velocity", zone.rigidVelocity);
      a.value("travel", zone.travel);
      a.value("reaction", zone.reaction);
      a.value("peak_reaction", zone.peakReaction);
      std::array<std::uint8_t, 3> driven{zone.driven[0], zone.driven[1], zone.driven[2]};
      a.value("driven", driven);
      for (int k = 0; k < 3; ++k) zone.driven[k] = driven[k];
    }
    a.array("rate", s_.zoneRate);
  }
  for (const ForceContributor& c : forceContributors())
    if (c.archive && c.present(s_)) {
      ArchiveGroup g(a, c.name);
      c.archive(s_, a);
    }
}

}  // namespace demix
