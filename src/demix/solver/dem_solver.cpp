#include "demix/solver/dem_solver.hpp"

#include <algorithm>

#include "demix/core/error.hpp"
#include "demix/coupling/fe_contact.hpp"
#include "demix/fem/fe_model.hpp"

namespace demix {

namespace {
// Sum of f(i) over [0, n) in fixed blocks added in order: the same result
// on any number of threads.
template <class F>
double deterministicSum(std::size_t n, F&& f) {
  constexpr std::size_t kBlock = 4096;
  const std::size_t blocks = (n + kBlock - 1) / kBlock;
  std::vector<double> partial(blocks, 0.0);
#pragma omp parallel for schedule(static)
  for (std::size_t b = 0; b < blocks; ++b) {
    double s = 0;
    const std::size_t end = std::min(n, (b + 1) * kBlock);
    for (std::size_t i = b * kBlock; i < end; ++i) s += f(i);
    partial[b] = s;
  }
  double total = 0;
  for (double s : partial) total += s;
  return total;
}
// Add to F and T what the pair interactions listed for one particle (CSR
// entries pair * 2 + side, side 1 when the particle is J) exert on it, in
// the fixed order of the list: links and contacts share this.
inline void addPairForces(int i, const int* start, const int* adj, const LinkForces* f, const double* shareI,
                          Vec3& F, Vec3& T) {
  for (int e = start[i]; e < start[i + 1]; ++e) {
    const int k = adj[e] >> 1;
    if (adj[e] & 1) {
      F -= f[k].forceOnI;
      T += (1.0 - shareI[k]) * f[k].couple;
    } else {
      F += f[k].forceOnI;
      T += shareI[k] * f[k].couple;
    }
  }
}
}  // namespace

DemSolver::DemSolver(Particles particles, CohesiveLinks links, std::vector<Zone> zones, double timeStep)
    : p_(std::move(particles)), l_(std::move(links)), zones_(std::move(zones)), dt_(timeStep) {
  if (!(dt_ > 0)) throw InputError("time step must be positive");
  zoneOf_.assign(p_.size(), -1);
  for (std::size_t z = 0; z < zones_.size(); ++z)
    for (int i : zones_[z].members)
      if (zoneOf_[i] < 0) zoneOf_[i] = int(z);
  zoneRate_.assign(zones_.size(), 0.0);
}

DemSolver::~DemSolver() = default;
DemSolver::DemSolver(DemSolver&&) noexcept = default;

void DemSolver::attachFem(FeModel fe, const MicroMacroParams& m, double tanFriction) {
  fe_ = std::make_unique<FeModel>(std::move(fe));
  FeContactParams c;
  c.stiffness.resize(p_.size());
  for (std::size_t i = 0; i < p_.size(); ++i) c.stiffness[i] = linkStiffness(m, p_.radius[i], p_.radius[i], p_.radius[i]).normal;
  const LinkStiffness unit = linkStiffness(m, 1, 1, 1);
  c.shearRatio = unit.shear / unit.normal;
  c.tanFriction = tanFriction;
  feContact_ = std::make_unique<FeContact>(*fe_, p_, std::move(c));
}

void DemSolver::computeLinkForces() {
  const auto n = std::ptrdiff_t(l_.size());
  const auto* ends = l_.ends.data();
  auto* state = l_.state.data();
  auto* out = l_.forces.data();
  const double* share = l_.shareI.data();
  const Vec3* x = p_.position.data();
  const Vec3* v = p_.velocity.data();
  const Vec3* w = p_.angularVelocity.data();
  const double dt = dt_;
  if (!l_.fracture.enabled) {
#pragma omp parallel for schedule(static)
    for (std::ptrdiff_t k = 0; k < n; ++k) {
      const int i = ends[k][0], j = ends[k][1];
      out[k] = updateElasticLink(state[k], share[k], x[i], x[j], v[i], v[j], w[i], w[j], dt);
    }
    return;
  }
  LinkFracture& f = l_.fracture;
  const double xi = f.softening, tanPhi = f.tanFriction;
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t k = 0; k < n; ++k) {
    if (f.broken[k]) {
      out[k] = LinkForces{0.0, Vec3::Zero(), Vec3::Zero()};
      continue;
    }
    const int i = ends[k][0], j = ends[k][1];
    const LinkGeometry g = updateShear(state[k], share[k], x[i], x[j], v[i], v[j], w[i], w[j], dt);
    double dif = 1.0;  // strengths raised at high strain rates (off by default)
    if (f.rate.enabled) {
      const double sample = (v[j] - v[i]).dot(g.normal) / state[k].restLength;
      f.filteredRate[k] = filterRate(f.filteredRate[k], sample, f.rate.filter);
      dif = dynamicIncreaseFactor(f.rate, f.filteredRate[k]);
    }
    const NormalResponse r = concreteNormalForce(state[k].kn, dif * f.tensileForce[k], xi,
                                                 g.length - state[k].restLength, f.maxStretch[k]);
    f.maxStretch[k] = r.maxStretch;
    const bool sheared = !r.ruptured && shearRupture(state[k].shearForce.norm(), r.force, dif * f.cohesionForce[k], tanPhi);
    if (r.ruptured || sheared) {
      f.broken[k] = sheared ? kBrokenInShear : kBrokenInTension;  // for ever: the pair may touch again as a contact
      state[k].shearForce.setZero();
      out[k] = LinkForces{0.0, Vec3::Zero(), Vec3::Zero()};
      continue;
    }
    out[k] = linkForces(g, r.force, state[k].shearForce);
  }
}

void DemSolver::enableContacts(const ContactParams& params) {
  c_.emplace();
  c_->params = params;
  updateContactList(*c_, p_, l_, true);
}

void DemSolver::computeContactForces() {
  Contacts& c = *c_;
  const auto n = std::ptrdiff_t(c.size());
  const Vec3* x = p_.position.data();
  const Vec3* v = p_.velocity.data();
  const Vec3* w = p_.angularVelocity.data();
  const double dt = dt_, tanPhi = c.params.tanFriction;
  const bool fracture = l_.fracture.enabled;
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t k = 0; k < n; ++k) {
    const int link = c.link[k];
    if (link >= 0 && !(fracture && l_.fracture.broken[link])) {  // the link still holds the pair
      c.forces[k] = LinkForces{0.0, Vec3::Zero(), Vec3::Zero()};
      continue;
    }
    const int i = c.pairs[k][0], j = c.pairs[k][1];
    c.forces[k] = contactForce(c.state[k], c.shareI[k], tanPhi, x[i], x[j], v[i], v[j], w[i], w[j], dt);
  }
}

void DemSolver::addPlaten(Platen w, const MicroMacroParams& m) {
  w.normal.normalize();
  double nearest = 1e300, rmax = 0;
  for (std::size_t i = 0; i < p_.size(); ++i) {
    nearest = std::min(nearest, (p_.position[i] - w.point).dot(w.normal) - p_.radius[i]);
    rmax = std::max(rmax, p_.radius[i]);
  }
  if (w.touch) w.point += nearest * w.normal;  // the outermost DE just touches the plane
  else if (nearest < -rmax)
    throw InputError("loading.platen '" + w.name + "' cuts " + std::to_string(-nearest) +
                     " m into the sample: its normal must point towards the sample, and its point lie on its surface "
                     "(or set touch = true)");
  else if (nearest > 0.5 * rmax)
    throw InputError("loading.platen '" + w.name + "' touches no DE: the nearest is " + std::to_string(nearest) +
                     " m away from its plane; place the platen on the sample");
  w.stiffness.resize(p_.size());
  for (std::size_t i = 0; i < p_.size(); ++i) w.stiffness[i] = linkStiffness(m, p_.radius[i], p_.radius[i], p_.radius[i]).normal;
  const LinkStiffness unit = linkStiffness(m, 1, 1, 1);  // K_S / K_N of Eq. (1) is the same for every pair
  w.shearStiffnessRatio = unit.shear / unit.normal;
  w.shear.assign(p_.size(), Vec3::Zero());
  w.force.assign(p_.size(), Vec3::Zero());
  platens_.push_back(std::move(w));
}

// Platen forces per DE (parallel, each DE its own entry), added to the
// link forces before integration; reactions summed in DE order.
void DemSolver::applyPlatens() {
  const auto n = std::ptrdiff_t(p_.size());
  for (Platen& w : platens_) {
    const Vec3 p = w.pointAt(time_);
    const Vec3 vw = w.velocity * ((w.travel(time_ + dt_) - w.travel(time_)) / dt_);
#pragma omp parallel for schedule(static)
    for (std::ptrdiff_t i = 0; i < n; ++i) {
      const double k = w.stiffness[i];
      w.force[i] = platenForce(k, k * w.shearStiffnessRatio, w.tanFriction, p, w.normal, vw, p_.position[i],
                               p_.radius[i], p_.velocity[i], p_.angularVelocity[i], dt_, w.shear[i]);
    }
    Vec3 r = Vec3::Zero();
    for (std::ptrdiff_t i = 0; i < n; ++i) r += w.force[i];
    w.reaction = r;
    work_ += r.dot(vw) * dt_;
    w.peakNormalForce = std::max(w.peakNormalForce, std::abs(r.dot(w.normal)));
  }
}

// The force and torque on one particle from its links, contacts and
// platens, summed in the same order by the gather and by force control.
void DemSolver::loadOn(int i, Vec3& F, Vec3& T) const {
  F.setZero();
  T.setZero();
  addPairForces(i, l_.adjacencyStart.data(), l_.adjacency.data(), l_.forces.data(), l_.shareI.data(), F, T);
  if (c_)
    addPairForces(i, c_->adjacencyStart.data(), c_->adjacency.data(), c_->forces.data(), c_->shareI.data(), F, T);
  for (const Platen& w : platens_) {
    F += w.force[i];
    T += (-p_.radius[i] * w.normal).cross(w.force[i]);
  }
  if (feContact_) feContact_->addTo(i, F, T);
  F += p_.mass[i] * gravity_;
}

void DemSolver::prepareZones() {
  for (std::size_t z = 0; z < zones_.size(); ++z) {
    Zone& zone = zones_[z];
    zoneRate_[z] = (zone.profile(time_ + dt_) - zone.profile(time_)) / dt_;
    for (int a = 0; a < 3; ++a)
      zone.driven[a] = zone.forceControlled[a] && (!zone.imposed[a] || time_ < zone.forceUntil);
    if (!(zone.driven[0] || zone.driven[1] || zone.driven[2]) || !(zone.mass > 0)) continue;
    // Force control: the zone as one rigid body, v(t + dt/2) = v(t - dt/2) +
    // dt (load + forces of the sample on it at t) / mass.
    Vec3 r = Vec3::Zero(), F, T;
    for (int i : zone.members)
      if (zoneOf_[i] == int(z)) {
        loadOn(i, F, T);
        r += F;
      }
    for (int a = 0; a < 3; ++a) {
      if (!zone.driven[a]) continue;
      double& v = zone.rigidVelocity[a];
      v += dt_ * (zone.force[a] * zone.forceProfile(time_) + r[a]) / zone.mass;
      // An actuator's end stop: the travel stays within +- stroke, and the
      // zone stops dead there (an inelastic stop) until the load turns back.
      if (zone.stroke > 0) v = (std::clamp(zone.travel[a] + dt_ * v, -zone.stroke, zone.stroke) - zone.travel[a]) / dt_;
      zone.travel[a] += dt_ * v;
    }
  }
}

// Sum the forces on each particle (in the fixed order of its lists), then
// advance it: free components by Newton, imposed ones by their zone.
void DemSolver::gatherAndIntegrate() {
  const auto n = std::ptrdiff_t(p_.size());
  const double dt = dt_;
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    Vec3 F, T;
    loadOn(int(i), F, T);
    p_.force[i] = F;
    p_.torque[i] = T;
    Vec3& v = p_.velocity[i];
    v += (dt / p_.mass[i]) * F;
    if (const int z = zoneOf_[i]; z >= 0) {
      const Zone& zone = zones_[z];
      const Vec3 imposed = zone.motionOf(p_.initialPosition[i]) * zoneRate_[z];
      for (int a = 0; a < 3; ++a) {
        if (zone.driven[a]) v[a] = zone.rigidVelocity[a];
        else if (zone.imposed[a]) v[a] = imposed[a];
      }
    }
    p_.angularVelocity[i] += (dt / p_.inertia[i]) * T;
    p_.position[i] += dt * v;
  }
}

// What holds each zone on its path acts on the sample with minus the link
// forces on its particles; its power over the step is the zones' work.
void DemSolver::updateReactions() {
  for (std::size_t z = 0; z < zones_.size(); ++z) {
    Zone& zone = zones_[z];
    Vec3 r = Vec3::Zero();
    const Vec3 rigid = zone.rigidVelocity;  // what the force-controlled components moved with this step
    for (int i : zone.members) {
      if (zoneOf_[i] != int(z)) continue;
      r += p_.force[i];
      const Vec3 v = zone.motionOf(p_.initialPosition[i]) * zoneRate_[z];
      for (int a = 0; a < 3; ++a)
        if (!zone.driven[a] && zone.imposed[a]) work_ -= p_.force[i][a] * v[a] * dt_;
    }
    zone.reaction = -r;
    zone.peakReaction = std::max(zone.peakReaction, r.norm());
    for (int a = 0; a < 3; ++a)
      if (zone.driven[a]) work_ += zone.force[a] * zone.forceProfile(time_) * rigid[a] * dt_;
  }
}

void DemSolver::step() {
  computeLinkForces();
  if (c_) {
    updateContactList(*c_, p_, l_);
    computeContactForces();
  }
  if (!platens_.empty()) applyPlatens();
  if (fe_) {
    fe_->computeForces();
    feContact_->update(p_, *fe_);
    feContact_->compute(p_, *fe_, dt_);
  }
  prepareZones();
  gatherAndIntegrate();
  if (fe_) fe_->integrate(time_, dt_);
  updateReactions();
  time_ += dt_;
  ++steps_;
}

Energies DemSolver::energies() const {
  Energies e;
  // The zones' DEs move as imposed: their kinetic energy belongs to the
  // loading device, not to the sample's balance with the zones' work.
  e.kinetic = deterministicSum(p_.size(), [&](std::size_t i) {
    if (zoneOf_[i] >= 0) return 0.0;
    return 0.5 * p_.mass[i] * p_.velocity[i].squaredNorm() + 0.5 * p_.inertia[i] * p_.angularVelocity[i].squaredNorm();
  });
  e.elastic = deterministicSum(l_.size(), [&](std::size_t k) { return linkEnergy(l_.state[k], l_.forces[k].normalForce); });
  if (c_)
    e.elastic += deterministicSum(c_->size(), [&](std::size_t k) { return linkEnergy(c_->state[k], c_->forces[k].normalForce); });
  e.work = work_;
  if (gravity_.squaredNorm() > 0)  // the work of constant gravity: its potential energy lost
    e.work += deterministicSum(p_.size(), [&](std::size_t i) {
      return p_.mass[i] * gravity_.dot(p_.position[i] - p_.initialPosition[i]);
    });
  if (fe_) {
    const FeEnergies f = fe_->energies();
    e.feKinetic = f.kinetic;
    e.feStrain = f.strain + feContact_->energy();
    e.kinetic += f.kinetic;
    e.elastic += e.feStrain;
    e.work += f.work;
  }
  return e;
}

}  // namespace demix
