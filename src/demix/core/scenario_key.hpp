#pragma once
// A scenario key, declared once where it is read or where the feature that
// owns it lives: its unit, default, range and one line of documentation.
// io/scenario reads and range-checks numbers from the declaration alone
// and refuses to read a key nobody declared; `demix keys` lists every
// declaration, and docs/scenario.md carries that list (a test keeps it
// current).
#include <limits>
#include <map>
#include <string>

namespace demix {

/// What a key holds; numbers and integers are read from the declaration.
enum class KeyType : unsigned char { Number, Integer, Flag, Text, Texts, Numbers, Vector, Points, Box, Tables };

struct KeyRange {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool loOpen = false, hiOpen = false;
};

struct ScenarioKey {
  const char* path;  ///< "section.key"; a key of each [[section]] table: "section.key" too
  const char* unit;  ///< numbers: "[Pa]", "[-]"; other types: what is expected ("string", "\"x\", \"y\", \"z\"")
  double byDefault = 0;  ///< numbers: taken when the scenario leaves the key out
  KeyRange range;        ///< numbers: what is accepted
  const char* doc = "";  ///< one line
  KeyType type = KeyType::Number;
  const char* shown = nullptr;  ///< the default in words where byDefault does not say it ("required", "off")

  /// A number (or an integer) with its default and range.
  constexpr ScenarioKey(const char* p, const char* u, double d, KeyRange r, const char* line,
                        KeyType t = KeyType::Number, const char* words = nullptr)
      : path(p), unit(u), byDefault(d), range(r), doc(line), type(t), shown(words) {}
  /// Any other value: what it is, its default in words, its doc line.
  constexpr ScenarioKey(const char* p, const char* what, const char* words, const char* line, KeyType t)
      : path(p), unit(what), doc(line), type(t), shown(words) {}

  bool numeric() const { return type == KeyType::Number || type == KeyType::Integer; }
  /// Its section: the path up to its last dot ("" for a top-level key).
  std::string section() const {
    const std::string p = path;
    const auto dot = p.rfind('.');
    return dot == std::string::npos ? "" : p.substr(0, dot);
  }
};

/// The values of the keys that force contributors declare, for a model:
/// the scenario's, else their defaults.
using ContributorKeys = std::map<std::string, double>;

/// Its value in `keys`, else its default (a model built without a scenario).
inline double keyValue(const ContributorKeys& keys, const ScenarioKey& k) {
  const auto it = keys.find(k.path);
  return it == keys.end() ? k.byDefault : it->second;
}

}  // namespace demix
