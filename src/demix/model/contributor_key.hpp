#pragma once
// The scenario keys a force contributor declares (model/force_contributor.hpp),
// apart so that the scenario can hold their values without the Model.
#include <map>
#include <string>

namespace demix {

/// A scenario key a contributor declares: read, checked and documented from
/// this declaration alone (io/scenario reads every entry's keys; `demix
/// keys` lists them; docs/scenario.md carries that list).
struct ContributorKey {
  const char* path;   ///< "section.key"
  const char* unit;   ///< "[-]", "[1/s]"
  double byDefault;   ///< taken when the scenario leaves it out
  double lo, hi;      ///< its range; [lo, hi) with hiOpen
  bool hiOpen;
  const char* doc;    ///< one line
};

/// Every declared key's value for a model: the scenario's, else its default.
using ContributorKeys = std::map<std::string, double>;

/// Its value in `keys`, else its default (a model built without a scenario).
inline double keyValue(const ContributorKeys& keys, const ContributorKey& k) {
  const auto it = keys.find(k.path);
  return it == keys.end() ? k.byDefault : it->second;
}

}  // namespace demix
