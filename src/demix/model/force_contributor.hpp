#pragma once
// A step is an ordered list of force contributors (forces/table.cpp): each
// computes its forces at time t for the whole model in one call, then adds
// them to the DEs block by block, in the table's order, so that the sum on
// every DE is the same on any number of threads. Dispatch happens once per
// contributor and block, never per link. docs/extending.md adds one.
#include <cstddef>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "demix/core/exact_sum.hpp"
#include "demix/core/state_archive.hpp"
#include "demix/core/scenario_key.hpp"
#include "demix/model/stores.hpp"

namespace demix {

struct DeMotion;  // model/spectral_step.hpp

/// The table's length is bounded so that Energies holds a fixed array.
constexpr std::size_t kMaxContributors = 16;

struct CriticalStep {
  double step = std::numeric_limits<double>::infinity();  ///< [s]; infinite: sets no bound
  std::string limitedBy;  ///< what sets it, for messages ("DEM", "bar 'rebar' element 3", ...)
};

/// The terms of the energy balance that contributors dissipate into: each
/// a column of series.csv and an entry of summary.json; `Own` is the
/// contributor's own term, "<name>_energy" (the damping's).
enum class Loss : unsigned char { Fracture, Friction, FeFriction, FePlastic, Bond, Own };

struct Dissipation {
  Loss into;
  /// Dissipated since t = 0 [J], exactly summed over what this process
  /// counts (Stores::counts), so that the processes' parts merge exactly.
  ExactSum (*joules)(const Stores&);
};

struct ForceContributor {
  const char* name;
  /// Whether this model has it (no FE parts: no FE contributors).
  bool (*present)(const Stores&);
  /// Forces at t into the contributor's own arrays (and the FE nodes').
  void (*compute)(Stores&);
  /// Add its force and torque on DEs [begin, end) to force[i], torque[i]
  /// (null: it acts on no DE). Called in parallel over disjoint blocks.
  void (*gather)(const Stores&, std::size_t begin, std::size_t end, Vec3* force, Vec3* torque);
  /// Energy stored in its springs now [J] (null: none), as `joules`.
  ExactSum (*energy)(const Stores&);
  /// The largest stable step it allows alone (null: it sets none). With a
  /// stiffness product (below), its bound on the DEs' spectrum: what the
  /// spectral estimate replaces (dem.time_step_bound).
  CriticalStep (*criticalStep)(const Stores&);
  /// Its history, for checkpoints (null: it keeps none).
  void (*archive)(Stores&, StateArchive&);
  /// What it dissipates, and into which term of the balance (empty: nothing).
  /// Model::energies sums them over the table; a contributor's `Own` term is
  /// "<name>_energy" in series.csv and summary.json, `name` in Python.
  std::span<const Dissipation> dissipates = {};
  // A contributor that the scenario switches on by keys of its own declares
  // them and sets itself up from them: the Model, the energy balance,
  // series.csv, summary.json and Python then carry it without knowing it.
  std::span<const ScenarioKey> keys = {};
  /// Set up in the built model from its keys' values (null: nothing to set).
  void (*attach)(Stores&, const ContributorKeys&) = nullptr;
  /// An array of its own state with one entry per DE (null: none). Spread
  /// over processes, an entry is current where its DE is owned; a
  /// checkpoint gathers it whole (parallel/decomposition).
  std::vector<double>* (*perDe)(Stores&) = nullptr;
  /// Spread over processes: what it keeps current only where it computes
  /// it, made whole on every process, for a checkpoint (null: nothing).
  void (*makeWhole)(Stores&) = nullptr;
  /// Its springs' elastic stiffness on the DEs, as a product: K u added
  /// into ku (null: none), for the spectral time step (model/spectral_step.hpp).
  void (*stiffness)(const Stores&, const DeMotion& u, DeMotion& ku) = nullptr;
};

/// Whether `c` counts a term of its own ("<name>_energy").
bool hasOwnLoss(const ForceContributor& c);

/// The contributors of a step, in the order they act.
std::span<const ForceContributor> forceContributors();
/// Every key the contributors declare, in table order.
std::vector<const ScenarioKey*> contributorKeys();

}  // namespace demix
