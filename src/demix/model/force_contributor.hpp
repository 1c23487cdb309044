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

#include "demix/core/state_archive.hpp"
#include "demix/model/contributor_key.hpp"
#include "demix/model/stores.hpp"

namespace demix {

/// The table's length is bounded so that Energies holds a fixed array.
constexpr std::size_t kMaxContributors = 16;

struct CriticalStep {
  double step = std::numeric_limits<double>::infinity();  ///< [s]; infinite: sets no bound
  std::string limitedBy;  ///< what sets it, for messages ("DEM", "bar 'rebar' element 3", ...)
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
  /// Energy stored in its springs now [J] (null: none).
  double (*energy)(const Stores&);
  /// The largest stable step it allows (null: it sets none).
  CriticalStep (*criticalStep)(const Stores&);
  /// Its history, for checkpoints (null: it keeps none).
  void (*archive)(Stores&, StateArchive&);
  // A contributor that the scenario switches on by keys of its own declares
  // them, sets itself up from them, and says what it dissipates: the Model,
  // the energy balance, series.csv, summary.json and Python then carry it
  // without knowing it.
  std::span<const ContributorKey> keys = {};
  /// Set up in the built model from its keys' values (null: nothing to set).
  void (*attach)(Stores&, const ContributorKeys&) = nullptr;
  /// Energy it has dissipated since t = 0 [J] (null: none); "<name>_energy"
  /// in series.csv and summary.json, `name` in Python's energies().
  double (*dissipated)(const Stores&) = nullptr;
};

/// The contributors of a step, in the order they act.
std::span<const ForceContributor> forceContributors();
/// Every key the contributors declare, in table order.
std::vector<const ContributorKey*> contributorKeys();

}  // namespace demix
