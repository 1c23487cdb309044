#pragma once
// Unilateral frictional contact between the FE parts themselves: the bars'
// nodes against the surfaces of solids and rigid bodies (an impactor
// striking a rebar, a bar pressed on a support). Without it an FE head
// passes through the bars once the concrete between them has given way.
//
// Each bar node is a sphere of the bar's radius; its partner is the deepest
// surface triangle it overlaps, one-sided as in the DE-FE contact
// (coupling/fe_contact.hpp). Nodes are an element apart, far closer than
// any face is wide, so a face cannot pass between them; an edge or a corner
// narrower than an element could.
//
// Normal force k overlap with the line-contact stiffness k = E* l: l the
// node's share of the bar's length, E* = 1 / ((1 - nu1^2) / E1 + (1 -
// nu2^2) / E2) of the two steels (the logarithmic factor of a cylinder on a
// plane left out). It is capped at m / (4 dt^2), m the lighter of the node
// and the face's lightest node (a rigid body's mass), as the DE-FE penalty
// is, so it sets no time step. Tangential: an incremental spring of
// stiffness 2 (1 - nu) / (2 - nu) k (Mindlin), capped by Coulomb.
//
// Pairs left out: a bar node welded to a part does not touch that part; a
// node that overlaps a surface at the start touches it only by what it
// enters beyond that.
#include <array>
#include <cstdint>
#include <vector>

#include "demix/core/state_archive.hpp"
#include "demix/fem/fe_model.hpp"

namespace demix {

class BarContact {
 public:
  BarContact(const FeModel& fe, double tanFriction);
  /// Whether the model has both bars and surfaces: without, nothing can touch.
  bool present() const { return !pairs_.empty(); }
  /// Forces at t, added to the bar nodes (force and moment) and to the
  /// face nodes, in pair order: the same sums on any thread count.
  void compute(FeModel& fe, double dt);
  std::size_t active() const;
  double energy() const;          ///< stored in the penalty springs [J]
  double frictionEnergy() const;  ///< dissipated by sliding since the start [J]
  double stiffness(std::size_t pair) const { return pairs_[pair].stiffness; }  ///< normal, before the cap [N/m]
  void archive(StateArchive& a);

 private:
  struct Pair {
    int node, part;        // bar node, surface part
    double radius;         // the bar's [m]
    double stiffness;      // E* l [N/m]
    double shearRatio;     // K_T / K_N [-]
    double mass;           // the node's [kg]
    double offset;         // overlap at the start [m]
  };
  struct Touch {
    double overlap = -1e300;
    int face = -1;
    Vec3 normal{Vec3::Zero()};   // from the face to the node
    std::array<double, 3> weight{0, 0, 0};
  };
  Touch deepest(const FeModel& fe, const Pair& pr, const Vec3& x) const;

  double tanFriction_;
  std::vector<Pair> pairs_;
  std::vector<std::vector<double>> faceMass_;    // per part: per face, its lightest node [kg]
  std::vector<std::array<Vec3, 2>> box_;         // per part: its nodes' box now
  // Per pair:
  std::vector<Vec3> shear_, force_;              // tangential history; force on the bar node
  std::vector<double> overlap_, k_, slid_;       // 0: apart; the penalty that acted; friction work
  std::vector<int> face_;                        // the acting face, or -1
  std::vector<std::array<double, 3>> weight_;    // of the contact point on its face
  std::vector<Vec3> normal_;                     // from the face to the node
};

}  // namespace demix
