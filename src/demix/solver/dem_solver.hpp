#pragma once
// The explicit central-difference time loop of the DEM. One step reads as
// its phases: link forces -> contacts -> platens -> FE internal and DE-FE
// contact forces -> zone velocities -> per particle, gather its forces and
// integrate (imposed components follow their zone) -> FE nodes -> zone
// reactions and work.
// Loops over links and over particles run in parallel with OpenMP; each
// writes only its own entries and sums in a fixed order, so results are the
// same bit for bit on any number of threads. A step allocates nothing.
#include <memory>
#include <optional>
#include <vector>

#include "demix/dem/cohesive_links.hpp"
#include "demix/dem/contacts.hpp"
#include "demix/dem/particles.hpp"
#include "demix/loading/platen.hpp"
#include "demix/loading/zones.hpp"

namespace demix {

class FeModel;
class FeContact;

struct Energies {
  double kinetic = 0;  ///< of the DEs outside zones, translation + rotation, velocities at t - dt/2 [J]
  double elastic = 0;  ///< stored in the links [J]
  double work = 0;     ///< done by the imposed zones, platens, FE drives and gravity since t = 0 [J]
  double feKinetic = 0, feStrain = 0;  ///< parts of the above from the FE model [J]
};

class DemSolver {
 public:
  /// Zones must not share particles (the first zone listing one keeps it).
  DemSolver(Particles particles, CohesiveLinks links, std::vector<Zone> zones, double timeStep);
  ~DemSolver();
  DemSolver(DemSolver&&) noexcept;

  /// Frictional contacts between DEs without an intact link (after fracture).
  void enableContacts(const ContactParams& params);
  /// A rigid platen; its contact stiffness follows Eq. (1) with D = R.
  /// Throws InputError if it touches no DE at the start.
  void addPlaten(Platen platen, const MicroMacroParams& stiffness);
  const std::vector<Platen>& platens() const { return platens_; }
  /// Steel and other FE parts, advanced in the same loop, in unilateral
  /// frictional contact with the DEs (penalty K_N of Eq. (1) with D = R,
  /// as the platens; see coupling/fe_contact.hpp).
  void attachFem(FeModel fe, const MicroMacroParams& stiffness, double tanFriction);
  FeModel* fem() { return fe_.get(); }
  const FeModel* fem() const { return fe_.get(); }
  const FeContact* feContact() const { return feContact_.get(); }
  /// Gravity on the DEs (the FE model has its own) [m/s^2].
  void setGravity(const Vec3& g) { gravity_ = g; }

  void step();
  void run(long steps) {
    for (long s = 0; s < steps; ++s) step();
  }
  Energies energies() const;

  const Particles& particles() const { return p_; }
  Particles& particles() { return p_; }
  const CohesiveLinks& links() const { return l_; }
  const std::optional<Contacts>& contacts() const { return c_; }
  const std::vector<Zone>& zones() const { return zones_; }
  double time() const { return time_; }
  double timeStep() const { return dt_; }
  long steps() const { return steps_; }

 private:
  void computeLinkForces();
  void computeContactForces();
  void prepareZones();
  void loadOn(int particle, Vec3& force, Vec3& torque) const;
  void gatherAndIntegrate();
  void updateReactions();
  void applyPlatens();

  Particles p_;
  CohesiveLinks l_;
  std::optional<Contacts> c_;
  std::vector<Zone> zones_;
  std::vector<Platen> platens_;
  std::unique_ptr<FeModel> fe_;
  std::unique_ptr<FeContact> feContact_;
  Vec3 gravity_{Vec3::Zero()};
  std::vector<int> zoneOf_;            // per particle: zone index or -1
  std::vector<double> zoneRate_;       // d profile / dt over the current step, per zone
  double dt_, time_ = 0, work_ = 0;
  long steps_ = 0;
};

}  // namespace demix
