#pragma once
// The whole state of a simulation and its explicit central-difference step.
// A step reads as its phases: every force contributor computes its forces
// (forces/table.cpp: cohesive links, contacts, platens, FE internal forces,
// DE-FE contact, bar contact, bond links, gravity, damping) -> their forces are summed on each DE
// in table order -> zone velocities (force control) -> per particle,
// integrate (imposed components follow their zone) -> FE nodes -> zone
// reactions and work.
// Loops over links and particles run in parallel with OpenMP; each writes
// only its own entries and sums in a fixed order, so results are the same
// bit for bit on any number of threads. A step allocates nothing.
#include <array>
#include <functional>
#include <string>
#include <vector>

#include "demix/core/exact_sum.hpp"
#include "demix/core/state_archive.hpp"
#include "demix/model/force_contributor.hpp"
#include "demix/model/stores.hpp"

namespace demix {

struct BondParams;
class Communicator;
struct Decomposition;

struct Energies {
  double kinetic = 0;  ///< of the DEs outside zones, translation + rotation, velocities at t - dt/2 [J]
  double elastic = 0;  ///< stored in the links, contacts and FE parts [J]
  double work = 0;     ///< done by the imposed zones, platens, FE drives and gravity since t = 0 [J]
  double fracture = 0; ///< dissipated by the links' softening and rupture since t = 0 [J]
  double friction = 0; ///< dissipated by sliding DE-DE contacts (broken links bearing included) [J]
  double feFriction = 0;  ///< dissipated by sliding DE-FE and FE-FE contacts [J]
  double bond = 0;        ///< dissipated by the steel-concrete bond links [J]
  double fePlastic = 0;   ///< dissipated by the bars' plasticity [J]
  double feKinetic = 0, feStrain = 0;  ///< parts of the above from the FE model [J]
  /// What each contributor with a term of its own (Loss::Own) has
  /// dissipated, by its index in forceContributors() (0 where absent) [J].
  std::array<double, kMaxContributors> byContributor{};

  /// The term a contributor's Dissipation goes to (not Loss::Own).
  double& term(Loss loss);
};

/// How the DEs' critical step is found (dem.time_step_bound).
enum class TimeStepBound {
  Spectral,    ///< the assembled stiffness's largest eigenvalue (model/spectral_step.hpp)
  Gershgorin,  ///< a bound per DE, every spring at its worst (dem/time_step.hpp)
};

/// What sets the step, decided once every store is in the model.
struct TimeStepChoice {
  double timeStep = 0;  ///< [s]
  CriticalStep critical;  ///< the smallest over the contributors
  bool given = false;   ///< dem.time_step, checked against `critical`
};

/// What an output reads of a model spread over processes.
struct StateNeeded {
  std::vector<int> des;    ///< these DEs' positions
  bool bondLinks = false;  ///< every bond link's state
};

class Model {
 public:
  /// Zones must not share particles (the first zone listing one keeps it).
  /// The time step is decided by decideTimeStep() once everything is attached.
  Model(Particles particles, CohesiveLinks links, std::vector<Zone> zones);
  ~Model();
  Model(Model&&) noexcept;
  Model& operator=(Model&&) noexcept;

  /// Frictional contacts between DEs without an intact link (after fracture).
  void enableContacts(const ContactParams& params);
  /// A rigid platen; its contact stiffness follows Eq. (1) with D = R.
  /// Throws InputError if it touches no DE at the start.
  void addPlaten(Platen platen, const MicroMacroParams& stiffness);
  /// Steel and other FE parts, advanced in the same loop, in unilateral
  /// frictional contact with the DEs (penalty K_N of Eq. (1) with D = R,
  /// as the platens; see coupling/fe_contact.hpp).
  void attachFem(FeModel fe, const MicroMacroParams& stiffness, double tanFriction);
  /// Steel-concrete bond links between the DEs and the FE bars
  /// (coupling/bond_links.hpp); after attachFem.
  void attachBond(const std::vector<BondParams>& laws);
  const BondLinks* bond() const { return s_.bond.get(); }
  /// Gravity on the DEs (the FE model has its own) [m/s^2].
  void setGravity(const Vec3& g) { s_.gravity = g; }

  /// The one place the step is chosen: `given` > 0 is checked against the
  /// critical step of every contributor (InputError naming the one it
  /// exceeds); otherwise safety x the smallest of them.
  TimeStepChoice decideTimeStep(double given, double safety, TimeStepBound bound = TimeStepBound::Gershgorin);
  /// The smallest critical step over the contributors present, now: the
  /// DEs' from their springs' assembled stiffness, or each contributor's
  /// own bound (Gershgorin), with the FE parts' and the damping's.
  CriticalStep criticalStep(TimeStepBound bound = TimeStepBound::Gershgorin) const;

  void step();
  void run(long steps) {
    for (long k = 0; k < steps; ++k) step();
  }
  Energies energies() const;
  /// Set up the contributors that the scenario switches on by their own keys
  /// (ForceContributor::keys, attach); before decideTimeStep.
  void configure(const ContributorKeys& keys);

  /// Wall time of the step's parts, from profileSteps(true) on: each force
  /// contributor present (by name), the sum on the DEs ("gather"), the DEs'
  /// integration with the zones ("integrate"), and the FE integration with
  /// the reactions ("fe_integrate"); spread over processes, also the
  /// contact list's test and its exchange across the parts
  /// ("contact_exchange") and the halo, with the wait for the neighbours
  /// ("halo"). Timing does not change the results.
  struct StepProfile {
    std::vector<std::pair<std::string, double>> seconds;  ///< per part, summed over the steps [s]
    long steps = 0;
  };
  void profileSteps(bool on);
  StepProfile stepProfile() const;

  /// Every array of every store, for checkpoints (io/checkpoint). Loading
  /// expects a model built from the same scenario.
  void archive(StateArchive& a);

  /// Spread the model over the processes of `comm` (parallel/decomposition),
  /// once built alike on each and its time step decided. From then on,
  /// step(), energies() and the zones' reactions are collective (every
  /// process calls them, in the same order) and give the bits of one
  /// process. A no-op on one process.
  /// `rebalanceAbove`: the busiest process's work over the mean past which
  /// the model is spread anew, at a contact list's build.
  void distribute(const Communicator& comm, double rebalanceAbove = 1.2);
  bool distributed() const { return parts_ != nullptr; }
  /// How often the work went out of balance and the model was spread anew.
  long rebalances() const { return rebalances_; }
  const Decomposition* decomposition() const { return parts_.get(); }
  /// Collective: `f` sees the stores as one process holds them, on every
  /// process (a checkpoint saved or loaded), and the model is spread anew
  /// after it. On one process, just f().
  void asOneProcess(const std::function<void()>& f);
  /// Collective: every DE's and bond link's state current on every
  /// process, and with `links` every link in links(); for outputs. A no-op
  /// on one process.
  void synchronise(bool links);
  /// Collective: the state that `needed` names current on every process
  /// (the same on each); for samples.
  void synchronise(const StateNeeded& needed);

  const Particles& particles() const { return s_.particles; }
  Particles& particles() { return s_.particles; }
  /// Spread over processes: every link, as of the last synchronise(true).
  const CohesiveLinks& links() const;
  const std::optional<Contacts>& contacts() const { return s_.contacts; }
  const std::vector<Zone>& zones() const { return s_.zones; }
  const std::vector<Platen>& platens() const { return s_.platens; }
  FeModel* fem() { return s_.fe.get(); }
  const FeModel* fem() const { return s_.fe.get(); }
  const FeContact* feContact() const { return s_.feContact.get(); }
  /// The DE-FE contacts acting now, over every process (collective).
  std::size_t activeFeContacts() const;
  const BarContact* barContact() const { return s_.barContact.get(); }  ///< null: no bar can touch a surface
  const Vec3& gravity() const { return s_.gravity; }
  double time() const { return s_.clock.time; }
  double timeStep() const { return s_.clock.timeStep; }
  long steps() const { return s_.clock.steps; }
  /// For force contributors, checkpoints and tests.
  Stores& stores() { return s_; }
  const Stores& stores() const { return s_; }

 private:
  void gatherForces();
  void sumZoneForces();
  void prepareZones();
  void integrate();
  void updateReactions();

  Stores s_;
  std::unique_ptr<Decomposition> parts_;  ///< null on one process
  /// Per zone, the forces of the sample on it (x, y, z) and the work of its
  /// imposed components over the step, summed over the processes.
  std::vector<ExactSum> zoneSums_;
  long rebalances_ = 0;
  double rebalanceAbove_ = 1.2;
  bool profiling_ = false;
  std::vector<double> profile_;  ///< per contributor in table order, then gather, integrate, fe_integrate, contact_exchange, halo [s]
  long profiledSteps_ = 0;
};

}  // namespace demix
