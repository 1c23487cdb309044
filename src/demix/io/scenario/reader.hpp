#pragma once
// What the scenario's sections are read with (io/scenario.cpp and one file
// per section beside this one): a Reader of typed values by dotted key that
// remembers which keys were read and rejects the rest, with "file:line: key"
// in every message; and the context every section function gets.
#include <toml++/toml.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <set>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "demix/core/error.hpp"
#include "demix/core/scenario_key.hpp"
#include "demix/io/scenario.hpp"

namespace demix::scenario_input {

/// The declaration of `path` ("material.cohesion", "fem.bar.diameter"), or
/// null: io/scenario.cpp gathers every section's and contributor's.
const ScenarioKey* findScenarioKey(const std::string& path);

// Each section's declarations, beside the function that reads it.
std::span<const ScenarioKey> geometryKeys();
std::span<const ScenarioKey> packingKeys();
std::span<const ScenarioKey> materialKeys();
std::span<const ScenarioKey> demKeys();
std::span<const ScenarioKey> loadingKeys();
std::span<const ScenarioKey> femKeys();
std::span<const ScenarioKey> calibrationKeys();
std::span<const ScenarioKey> outputKeys();

// Reads typed values by dotted key, remembers which keys were read, and
// rejects the rest at the end: one message per mistake, with its line.
class Reader {
 public:
  /// `overrides`: key -> "--set key=value" for the keys given on the command
  /// line, so that their mistakes are blamed on --set, not on the file.
  /// `table`: the declared section of a [[table]]'s reader ("fem.bar."),
  /// where `prefix` names the table for messages ("fem.bar[2].").
  Reader(const toml::table& root, std::string file, std::string prefix = "",
         const std::map<std::string, std::string>* overrides = nullptr, std::string table = "")
      : root_(root), file_(std::move(file)), prefix_(std::move(prefix)), table_(std::move(table)),
        overrides_(overrides) {}

  bool has(const std::string& key) const { return bool(root_.at_path(key).node()); }

  /// The key's declaration; reading a key nobody declared is a bug of demix.
  const ScenarioKey& declared(const std::string& key) const {
    const ScenarioKey* k = findScenarioKey(table_ + key);
    if (!k) throw std::logic_error("scenario key '" + table_ + key + "' is read but not declared (io/scenario)");
    return *k;
  }

  /// A declared number: its default when absent, else checked against its range.
  double number(const std::string& key) { return numberOr(key, declared(key).byDefault); }
  /// The same with a default that depends on other keys.
  double numberOr(const std::string& key, double def) {
    const ScenarioKey& k = declared(key);
    const toml::node* n = take(key);
    if (!n) return def;
    double v;
    if (auto f = n->as_floating_point()) v = f->get();
    else if (auto i = n->as_integer()) v = double(i->get());
    else fail(n, key, "expected a number");
    const KeyRange& r = k.range;
    bool ok = (r.loOpen ? v > r.lo : v >= r.lo) && (r.hiOpen ? v < r.hi : v <= r.hi);
    if (!ok) fail(n, key, "expected a value in " + range(r.lo, r.hi, r.loOpen, r.hiOpen) + ", got " + toml_value(v));
    return v;
  }
  /// A declared integer: its default when absent, else checked against its range.
  std::int64_t integer(const std::string& key) {
    const ScenarioKey& k = declared(key);
    const toml::node* n = take(key);
    if (!n) return std::int64_t(k.byDefault);
    auto i = n->as_integer();
    if (!i) fail(n, key, "expected an integer");
    if (double(i->get()) < k.range.lo || double(i->get()) > k.range.hi)
      fail(n, key, "expected an integer in [" + integerText(k.range.lo) + ", " + integerText(k.range.hi) + "], got " +
                       std::to_string(i->get()));
    return i->get();
  }

  /// A non-empty list of numbers, each in the range; empty if absent.
  std::vector<double> numbers(const std::string& key, double lo, double hi, bool loOpen = false) {
    const toml::node* n = take(key);
    std::vector<double> out;
    if (!n) return out;
    const toml::array* a = n->as_array();
    if (!a || a->empty()) fail(n, key, "expected a list of numbers, like [1.5, 2, 3]");
    for (const auto& el : *a) {
      const auto v = el.value<double>();
      if (!v || !std::isfinite(*v) || (loOpen ? !(*v > lo) : !(*v >= lo)) || !(*v <= hi))
        fail(&el, key, "expected numbers in " + range(lo, hi, loOpen, false));
      out.push_back(*v);
    }
    return out;
  }

  /// A non-empty list of strings; empty if absent.
  std::vector<std::string> strings(const std::string& key) {
    const toml::node* n = take(key);
    std::vector<std::string> out;
    if (!n) return out;
    const toml::array* a = n->as_array();
    if (!a || a->empty()) fail(n, key, "expected a list of strings, like [\"a\", \"b\"]");
    for (const auto& el : *a) {
      if (!el.as_string()) fail(&el, key, "expected a list of strings, like [\"a\", \"b\"]");
      out.push_back(el.as_string()->get());
    }
    return out;
  }

  bool boolean(const std::string& key, bool def) {
    const toml::node* n = take(key);
    if (!n) return def;
    auto b = n->as_boolean();
    if (!b) fail(n, key, "expected true or false");
    return b->get();
  }

  std::string string(const std::string& key, const std::string& def, const std::vector<std::string>& allowed = {}) {
    const toml::node* n = take(key);
    if (!n) return def;
    auto s = n->as_string();
    if (!s) fail(n, key, "expected a string");
    if (!allowed.empty() && std::find(allowed.begin(), allowed.end(), s->get()) == allowed.end()) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + ("\"" + a + "\"");
      fail(n, key, "expected one of " + list + ", got \"" + s->get() + "\"");
    }
    return s->get();
  }

  /// A box [[xmin, ymin, zmin], [xmax, ymax, zmax]] [m], or nullopt if absent.
  std::optional<Box3> box(const std::string& key) {
    const toml::node* n = take(key);
    if (!n) return std::nullopt;
    const toml::array* w = n->as_array();
    auto corner = [&](std::size_t k) -> std::optional<Vec3> {
      if (!w || w->size() != 2 || !(*w)[k].as_array() || (*w)[k].as_array()->size() != 3) return std::nullopt;
      Vec3 v;
      for (int a = 0; a < 3; ++a) {
        auto x = (*(*w)[k].as_array())[a].value<double>();
        if (!x || !std::isfinite(*x)) return std::nullopt;
        v[a] = *x;
      }
      return v;
    };
    const auto lo = corner(0), hi = corner(1);
    if (!lo || !hi) fail(n, key, "expected a box [[xmin, ymin, zmin], [xmax, ymax, zmax]] of finite numbers [m]");
    Box3 b;
    b.lo = *lo;
    b.hi = *hi;
    return b;
  }

  Vec3 positiveVec3(const std::string& key, const Vec3& def) {
    if (!has(key)) return def;
    const Vec3 v = vec3(key, def);
    if (!(v.minCoeff() > 0)) fail(root_.at_path(key).node(), key, "expected three positive lengths [m], like [0.1, 0.1, 0.2]");
    return v;
  }

  void markSection(const std::string& key) {
    if (auto n = root_.at_path(key).node()) {
      if (!n->is_table()) fail(n, key, "expected a section [" + key + "]");
      used_.insert(key);
    }
  }

  /// The first key that nobody read is a mistake (a typo, a misplaced key).
  void rejectUnknown() const { walk(root_, ""); }

  [[noreturn]] void fail(const toml::node* n, const std::string& key, const std::string& what) const {
    if (const std::string* o = override(prefix_ + key)) throw InputError::at(*o, 0, prefix_ + key, what);
    std::string file = file_;
    long line = 0;
    if (n) {
      const auto& src = n->source();
      if (src.path && !src.path->empty()) file = *src.path;
      line = long(src.begin.line);
    }
    throw InputError::at(file, line, prefix_ + key, what);
  }

  /// Keys that make sense only together: true if all are given, false if
  /// none; a partial set fails naming the first missing key.
  bool allOrNone(std::initializer_list<const char*> keys, const std::string& what) {
    int given = 0;
    for (const char* k : keys) given += has(k);
    if (given == 0) return false;
    for (const char* k : keys)
      if (!has(k)) fail(root_.at_path(std::string(k).substr(0, std::string(k).find('.'))).node(), k, what);
    return true;
  }

  /// Calls f(reader, table node) for each table of the array [[key]],
  /// each reader prefixed "key[n]." for messages.
  template <class F>
  void forEachTable(const std::string& key, F&& f) {
    const toml::node* n = take(key);
    if (!n) return;
    const toml::array* arr = n->as_array();
    if (!arr || !arr->is_array_of_tables()) fail(n, key, "expected [[" + key + "]] tables");
    int k = 0;
    for (const auto& el : *arr) {
      Reader sub(*el.as_table(), file_, prefix_ + key + "[" + std::to_string(++k) + "].", overrides_,
                 table_ + key + ".");
      f(sub, el);
      sub.rejectUnknown();
    }
  }

  /// A list of points [[x, y, z], ...] [m].
  std::vector<Vec3> points(const std::string& key) {
    const toml::node* n = take(key);
    std::vector<Vec3> out;
    const toml::array* a = n ? n->as_array() : nullptr;
    if (!a) fail(n, key, "expected a list of points [[x, y, z], ...] [m]");
    for (const auto& el : *a) {
      const toml::array* p = el.as_array();
      Vec3 v;
      for (int k = 0; k < 3; ++k) {
        auto x = p && p->size() == 3 ? (*p)[k].value<double>() : std::nullopt;
        if (!x || !std::isfinite(*x)) fail(&el, key, "expected each point as three finite numbers [x, y, z] [m]");
        v[k] = *x;
      }
      out.push_back(v);
    }
    return out;
  }

  /// Calls f(reader, table node) for the table [key] (a reader prefixed
  /// "key."), or for each table of the array [[key]].
  template <class F>
  void forOneOrEachTable(const std::string& key, F&& f) {
    const toml::node* n = root_.at_path(key).node();
    if (!n || !n->is_table()) return forEachTable(key, f);
    Reader sub(*n->as_table(), file_, prefix_ + key + ".", overrides_, table_ + key + ".");
    f(sub, *n);
    sub.rejectUnknown();
    markTree(*n->as_table(), key);
  }

  /// Mark a key as read (for arrays handled by the caller).
  void markUsed(const std::string& key) {
    declared(key);
    used_.insert(key);
  }

  Vec3 vec3(const std::string& key, const Vec3& def) {
    const toml::node* n = take(key);
    if (!n) return def;
    auto a = n->as_array();
    if (!a || a->size() != 3) fail(n, key, "expected an array of three numbers, like [0, 0, -1e-5]");
    Vec3 v;
    for (int k = 0; k < 3; ++k) {
      auto x = (*a)[k].value<double>();
      if (!x) fail(n, key, "expected three numbers");
      if (!std::isfinite(*x))
        fail(n, key, "component " + std::to_string(k + 1) + " is " + toml_value(*x) + ": expected three finite numbers");
      v[k] = *x;
    }
    return v;
  }

 private:
  const toml::node* take(const std::string& key) {
    declared(key);
    auto n = root_.at_path(key).node();
    asked_.insert(key);
    if (n) used_.insert(key);
    return n;
  }

  // The key asked for beside `key` (same section) that is nearest to it in
  // edits, if near enough to be a typo of it: "" when none.
  std::string nearest(const std::string& key) const {
    const auto dot = key.rfind('.');
    const std::string section = dot == std::string::npos ? "" : key.substr(0, dot + 1);
    std::string best;
    std::size_t bestDistance = std::max<std::size_t>(2, (key.size() - section.size()) / 4) + 1;
    for (const auto& k : asked_) {
      if (k.size() <= section.size() || k.compare(0, section.size(), section) != 0 ||
          k.find('.', section.size()) != std::string::npos)
        continue;
      const std::size_t d = editDistance(key.substr(section.size()), k.substr(section.size()));
      if (d < bestDistance) bestDistance = d, best = k;
    }
    return best;
  }

  static std::size_t editDistance(const std::string& a, const std::string& b) {
    std::vector<std::size_t> row(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
      std::size_t diagonal = row[0];
      row[0] = i;
      for (std::size_t j = 1; j <= b.size(); ++j) {
        const std::size_t up = row[j];
        row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
        diagonal = up;
      }
    }
    return row[b.size()];
  }

  void markTree(const toml::table& t, const std::string& key) {
    used_.insert(key);
    for (const auto& [k, v] : t)
      if (auto sub = v.as_table()) markTree(*sub, key + "." + std::string(k.str()));
      else used_.insert(key + "." + std::string(k.str()));
  }

  void walk(const toml::table& t, const std::string& prefix) const {
    for (const auto& [k, v] : t) {
      std::string key = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
      if (!used_.count(key)) {
        std::string hint = prefix.empty() ? "unknown section or key" : "unknown key in [" + prefix + "]";
        const std::string near = nearest(key);
        if (!near.empty()) hint += ": did you mean '" + near + "'?";
        fail(&v, key, hint + " (see docs/scenario.md for the keys demix knows)");
      }
      if (auto sub = v.as_table()) walk(*sub, key);
    }
  }

  static std::string toml_value(double v) {
    std::ostringstream s;
    s << v;
    return s.str();
  }
  static std::string integerText(double x) {
    return x >= 9.2e18 ? std::string("inf") : std::to_string(std::int64_t(x));
  }
  static std::string range(double lo, double hi, bool lo_open, bool hi_open) {
    return std::string(lo_open ? "(" : "[") + toml_value(lo) + ", " + toml_value(hi) + (hi_open ? ")" : "]");
  }

  // "--set ..." if `key`, or a section above it, came from the command line.
  const std::string* override(const std::string& key) const {
    if (!overrides_) return nullptr;
    for (const auto& [k, text] : *overrides_)
      if (k == key || k.rfind(key + ".", 0) == 0 || key.rfind(k + ".", 0) == 0) return &text;
    return nullptr;
  }

  const toml::table& root_;
  std::string file_;
  std::string prefix_;
  std::string table_;  ///< the declared section of a [[table]]'s keys, "fem.bar."; "" at the root
  const std::map<std::string, std::string>* overrides_;
  std::set<std::string> used_;
  std::set<std::string> asked_;  ///< every key looked up, present or not: the keys this reader knows
};

// Apply "a.b.c=value" over the parsed table; returns the key.

inline constexpr double kInf = std::numeric_limits<double>::infinity();
inline constexpr double kDeg = std::numbers::pi / 180;  // angles are given in degrees

// loading.test: the one table of names.
inline constexpr std::pair<LoadingTest, const char*> kLoadingTests[] = {{LoadingTest::Compression, "compression"},
                                                                 {LoadingTest::Tension, "tension"},
                                                                 {LoadingTest::Shear, "shear"},
                                                                 {LoadingTest::Zones, "zones"}};

/// Whether some entry of `list` is called `name`.
template <class List>
bool isNamed(const List& list, const std::string& name) {
  for (const auto& x : list)
    if (x.name == name) return true;
  return false;
}

/// What a section function reads from: the parsed file, the reader, the
/// file's path and the --set keys.
struct Input {
  const toml::table& root;
  Reader& r;
  const std::string& path;
  const std::map<std::string, std::string>& given;  ///< key -> "--set key=value"
  /// Every path key resolves the same way: against the scenario file's
  /// folder when written in the file, against the working directory when
  /// given with --set (as the shell's other arguments are).
  std::string pathKey(const std::string& key, const std::string& def = "") const {
    std::filesystem::path p(r.string(key, def));
    if (p.is_relative() && !given.count(key)) p = std::filesystem::path(path).parent_path() / p;
    return p.lexically_normal().string();
  }
};

// One function per section, in the order they are read (a later one may
// look at an earlier one's values).
void readGeometry(const Input& in, Scenario& s);
void readPacking(const Input& in, Scenario& s);
void readMaterial(const Input& in, Scenario& s);
void readDem(const Input& in, Scenario& s);
void readLoading(const Input& in, Scenario& s);
void readFem(const Input& in, Scenario& s);
void readCalibrationSection(const Input& in, Scenario& s);
void readOutput(const Input& in, Scenario& s);

}  // namespace demix::scenario_input
