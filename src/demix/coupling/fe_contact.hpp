#pragma once
// Unilateral frictional contact between the DEs and the FE model: spheres
// against the surface triangles of solids and rigid bodies, and against
// bars (a cylinder of the bar's radius around each element). Penalty
// normal force k overlap, incremental tangential force capped by Coulomb.
//
// Faces are one-sided: a face acts on a sphere whose centre lies in front
// of it. A sphere pushed through a part thinner than its radius would be
// lost; the penalty keeps overlaps far below that.
//
// One contact per DE and FE part: the deepest of the part's features that
// the sphere overlaps (a sphere on an edge of a convex part would
// otherwise count twice). Its friction history lives with that pair.
// The forces go to the FE nodes by the barycentric weights of the contact
// point, which keeps force and moment balance; bars also take the moment of
// the force about their axis.
//
// The penalty K is the DE's own (Eq. (1) with D = R, as for platens),
// capped at m / (4 dt^2) with m the lighter of the DE and the feature's
// lightest node: a light FE node on a stiff spring would otherwise set the
// time step. The cap keeps omega dt <= sqrt(n) / 2 for a node under n full
// contacts at once: stable up to about 16; a node carries a few.
//
// Candidates come from a cell grid over the FE features, with a skin: the
// list is rebuilt only when DEs and FE nodes together moved more than it.
//
// DEs embedded in a bar at the start (the padding fills the concrete
// without a hole for the rebars, so DEs lie across them) touch it only by
// what they overlap beyond their initial overlap: the bar's volume is
// concrete's too, and pushing those DEs out would blow the model apart.
#include <array>
#include <cstdint>
#include <vector>

#include "demix/core/exact_sum.hpp"
#include "demix/core/state_archive.hpp"
#include "demix/coupling/bond_law.hpp"
#include "demix/dem/particles.hpp"
#include "demix/fem/fe_model.hpp"

namespace demix {

struct BondLinks;
class Communicator;

/// A DE-FE contact's share of the FE nodes' forces: what a process sends
/// the others when the DEs are spread over several.
struct FeNodeShare {
  double de, feature;
  double weight[3];
  double force[3], moment[3];  ///< on the FE part: at the contact point, and about the bar's axis
};

struct FeContactParams {
  std::vector<double> stiffness;   ///< per DE: normal penalty K [N/m]
  double shearRatio = 0;           ///< K_S / K_N [-]
  double tanFriction = 0;          ///< tan(Phi_c) [-]
  double skin = 0;                 ///< [m]; 0: a fifth of the largest DE radius
};

class FeContact {
 public:
  FeContact(const FeModel& fe, const Particles& p, FeContactParams params);

  /// Rebuild the candidates if the skin may have been crossed (or `force`).
  /// Spread over processes (`comm`), of the `owned` DEs only, on the moves
  /// of every process's.
  void update(const Particles& p, const FeModel& fe, bool force = false, const std::vector<std::uint8_t>& owned = {},
              const Communicator* comm = nullptr);
  /// Contact forces at time t: kept per DE for the gather, and added to the
  /// FE nodes (force, and moment for bar nodes).
  void compute(const Particles& p, FeModel& fe, double dt) {
    computeContacts(p, fe, dt);
    addToNodes(fe);
  }
  /// Its two halves: the contacts' forces; their shares onto the FE nodes, in group order.
  void computeContacts(const Particles& p, const FeModel& fe, double dt);
  void addToNodes(FeModel& fe) const;
  /// Spread over processes: the acting contacts' shares, in group order
  /// (by DE); and every process's, merged in DE order, onto the FE nodes:
  /// the sums of one process.
  void sharesOfActive(std::vector<FeNodeShare>& out) const;
  void addShares(const std::vector<FeNodeShare>& merged, FeModel& fe) const;
  /// Keep the candidates of the `owned` DEs only; `earlier`: this process
  /// counts what the earlier lists slid.
  void keepOwned(const std::vector<std::uint8_t>& owned, bool earlier);
  /// The candidates held here with their state, into bytes; and the whole
  /// list again from every process's (`offsets`: where each one's starts),
  /// in DE order, as one process holds it. Then positionsAtBuild() is
  /// current for this process's DEs only, and the caller fills the rest.
  void packOwned(std::vector<char>& out) const;
  void unpackWhole(const std::vector<char>& all, const std::vector<std::size_t>& offsets);
  std::vector<Vec3>& positionsAtBuild() { return deAtBuild_; }
  /// Add what the FE model exerts on DE i.
  void addTo(int i, Vec3& force, Vec3& torque) const {
    for (int g = deStart_[i]; g < deStart_[i + 1]; ++g) {
      force += force_[g];
      torque += torque_[g];
    }
  }
  std::size_t candidates() const { return groups_.size(); }
  std::size_t active() const;
  double energy() const { return energySum().value(); }  ///< stored in the penalty springs [J]
  ExactSum energySum() const;
  /// Dissipated by friction since the start: what the shear springs lost to
  /// sliding (trial less limit) and on parting [J].
  double frictionEnergy() const { return frictionSum().value(); }
  ExactSum frictionSum() const;
  double maxOverlap() const;  ///< of the acting contacts [m]
  long rebuilds() const { return rebuilds_; }
  /// A DE bonded to a bar (bond_links.hpp) touches that bar, while its
  /// bond's normal spring holds, only where it enters the steel and without
  /// friction: the bond link is its interface. Once the link has broken,
  /// contact acts in full again. `bond` must outlive this.
  void setBond(const BondLinks& bond);
  /// The candidate list and every contact's history, for checkpoints.
  void archive(StateArchive& a);

 private:
  struct Feature {
    int part;
    int count;                 // 2: bar segment, 3: triangle
    std::array<int, 3> nodes;
    double radius;             // bars
    double mass;               // the lightest node (a rigid body's mass for its nodes) [kg]
    int element;               // bars: the beam element (a broken one touches nothing), else -1
  };
  struct Group {
    int de, part, first, count;  // candidate features: features_[first, first + count)
  };
  void rebuild(const Particles& p, const FeModel& fe, const std::vector<std::uint8_t>& owned, const Communicator* comm);

  FeContactParams params_;
  std::vector<Feature> features_;
  std::vector<Group> groups_;
  std::vector<int> candidates_;      // feature ids, by group
  std::vector<int> deStart_;         // CSR: groups of DE i
  std::vector<Vec3> shear_;          // per group: tangential force history
  std::vector<double> slid_;         // per group: friction work since the last rebuild
  double slidBefore_ = 0;            // friction work of the groups of earlier lists
  std::vector<Vec3> force_, torque_; // per group: on the DE
  std::vector<double> overlap_;      // per group (0: apart)
  std::vector<double> stiffness_;    // per group: the penalty that acted
  std::vector<int> feature_;         // per group: the acting feature
  std::vector<std::array<double, 3>> weight_;  // barycentric weights of the contact point
  std::vector<Vec3> arm_;            // bars: from the axis to the contact point
  std::vector<Vec3> deAtBuild_, feAtBuild_;
  std::vector<std::array<int, 2>> bonded_;  // (DE, part) pairs with a bond link, sorted
  std::vector<int> bondedLink_;             // their link
  const std::vector<BondNormalState>* bondState_ = nullptr;
  std::vector<int> groupBond_;              // per group: its bond link, or -1
  std::vector<std::array<int, 2>> embedded_;  // (DE, bar part) pairs overlapping at the start, sorted
  std::vector<double> embeddedOverlap_;       // their initial overlap [m]
  std::vector<double> groupOffset_;           // per group: the initial overlap its bar contact starts from [m]
  void findEmbedded(const Particles& p, const FeModel& fe);
  // visit(v) on every array with one entry per group (of `self`, const or not).
  template <class Self, class Visit>
  static void forEachGroupArray(Self& self, Visit&& visit) {
    visit(self.shear_), visit(self.slid_), visit(self.force_), visit(self.torque_), visit(self.overlap_);
    visit(self.stiffness_), visit(self.feature_), visit(self.weight_), visit(self.arm_), visit(self.groupBond_);
    visit(self.groupOffset_);
  }
  /// Keep the groups `rows`, in that order, with their candidates and state.
  void selectGroups(const std::vector<std::size_t>& rows);
  /// deStart_ from groups_ (its size kept: one more than the DEs).
  void indexByDe();
  void findBonds();
  long rebuilds_ = 0;
};

}  // namespace demix
