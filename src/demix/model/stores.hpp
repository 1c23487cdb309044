#pragma once
// Everything a step reads and writes, in one place: the stores of a Model.
// Force contributors (forces/) and checkpoints see these; users of a Model
// go through its accessors.
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <optional>
#include <vector>

#include "demix/core/vec3.hpp"
#include "demix/dem/cohesive_links.hpp"
#include "demix/dem/contacts.hpp"
#include "demix/dem/particles.hpp"
#include "demix/loading/platen.hpp"
#include "demix/loading/zones.hpp"

namespace demix {

class Communicator;
class FeModel;
class FeContact;
class BarContact;
struct BondLinks;

/// Simulated time and steps.
struct Clock {
  double timeStep = 0;  ///< [s]; 0 until the Model decides it
  double time = 0;      ///< [s]
  long steps = 0;
};

struct Stores {
  Particles particles;
  CohesiveLinks links;
  std::optional<Contacts> contacts;     ///< after fracture: frictional contacts between DEs
  std::vector<Zone> zones;
  std::vector<Platen> platens;
  std::unique_ptr<FeModel> fe;          ///< steel and other FE parts
  std::unique_ptr<FeContact> feContact; ///< between the DEs and the FE parts
  std::unique_ptr<BarContact> barContact; ///< between the FE bars and the other FE parts
  std::unique_ptr<BondLinks> bond;      ///< steel-concrete bond between the DEs and the FE bars
  Vec3 gravity{Vec3::Zero()};           ///< on the DEs [m/s^2] (the FE model has its own)
  Clock clock;
  double work = 0;                      ///< of zones and platens since t = 0 [J]
  std::vector<int> zoneOf;              ///< per particle: zone index or -1
  std::vector<double> zoneRate;         ///< d profile / dt over the current step, per zone
  /// The state of the contributors that keep their own (forces/damping.cpp),
  /// by contributor name: set by their attach(), found by ownState().
  std::map<std::string, std::shared_ptr<void>, std::less<>> own;
  /// Spread over several processes (parallel/decomposition): 1 for the DEs
  /// this process owns, whose forces it sums and whose motion it integrates
  /// (empty: one process, which owns them all). Sums of the energy balance
  /// count a DE where it is owned, and a link or a contact where its first
  /// DE is, so that each is counted once.
  std::vector<std::uint8_t> owned;
  /// Whether this process counts what every process holds the same
  /// (a sum over earlier contact lists): the first one only.
  bool countsShared = true;
  /// Spread over processes: the run's, for the contributors whose forces
  /// on the FE nodes (held whole by every process) come from owned DEs
  /// (null: one process).
  const Communicator* comm = nullptr;

  Stores();
  ~Stores();
  Stores(Stores&&) noexcept;
  Stores& operator=(Stores&&) noexcept;
};

/// Whether this process counts DE `i` in sums (Stores::owned).
inline bool counts(const Stores& s, std::size_t i) { return s.owned.empty() || s.owned[i]; }

/// A contributor's own state, or null before its attach() made it. Shallow
/// const: a gather may write its own DEs' entries through it.
template <class T>
T* ownState(const Stores& s, std::string_view name) {
  const auto it = s.own.find(name);
  return it == s.own.end() ? nullptr : static_cast<T*>(it->second.get());
}
template <class T>
T& makeOwnState(Stores& s, const std::string& name) {
  auto state = std::make_shared<T>();
  T& t = *state;
  s.own[name] = std::move(state);
  return t;
}

}  // namespace demix
