#include "demix/io/scenario.hpp"

#include "demix/model/force_contributor.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <optional>
#include <map>
#include <set>
#include <sstream>
#include <fmt/format.h>

#include "demix/core/error.hpp"
#include "demix/io/scenario/reader.hpp"

namespace demix {

namespace {
using namespace scenario_input;

const ScenarioKey kTitleKey{"title", "string", "\"\"", "copied to summary.json and plots", KeyType::Text};

// How an error names an override: as the user wrote it, on the command line
// (--set key=value) or in Python (overrides["key"] = value).
std::string overrideName(const std::string& assignment, OverrideStyle style) {
  if (style == OverrideStyle::CommandLine) return "--set " + assignment;
  const auto eq = assignment.find('=');
  if (eq == std::string::npos) return "overrides[\"" + assignment + "\"]";
  return "overrides[\"" + assignment.substr(0, eq) + "\"] = " + assignment.substr(eq + 1);
}

std::string applyOverride(toml::table& root, const std::string& assignment, OverrideStyle style) {
  const std::string name = overrideName(assignment, style);
  auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError(name + ": expected KEY=VALUE, like geometry.tets_per_edge=5");
  auto trim = [](std::string t) {
    const auto b = t.find_first_not_of(" \t"), e = t.find_last_not_of(" \t");
    return b == std::string::npos ? std::string() : t.substr(b, e - b + 1);
  };
  std::string key = trim(assignment.substr(0, eq)), value = trim(assignment.substr(eq + 1));
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + value, std::string_view(name));
  } catch (const toml::parse_error& e) {
    throw InputError(name + (style == OverrideStyle::CommandLine
                                 ? ": the value is not valid TOML (quote strings: key=\"text\")"
                                 : ": expected a number, bool, string, list or dict"));
  }
  toml::table* t = &root;
  std::size_t start = 0;
  for (;;) {
    auto dot = key.find('.', start);
    std::string part = key.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (dot == std::string::npos) {
      t->insert_or_assign(part, *parsed.get("v"));
      return key;
    }
    auto [it, fresh] = t->insert(part, toml::table{});
    t = it->second.as_table();
    if (!t) throw InputError(name + ": '" + part + "' is a value, not a section");
    start = dot + 1;
  }
}

}  // namespace

bool isTomlValue(const std::string& text) {
  try {
    [[maybe_unused]] const auto parsed = toml::parse("v = " + text);
    return true;
  } catch (const toml::parse_error&) {
    return false;
  }
}

std::string tomlString(const std::string& text) {
  std::string out = "\"";
  for (const char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    if (ch == '"' || ch == '\\') out += std::string("\\") + ch;
    else if (ch == '\n') out += "\\n";
    else if (ch == '\t') out += "\\t";
    else if (c < 0x20 || c == 0x7f) out += fmt::format("\\u{:04x}", c);
    else out += ch;
  }
  return out + "\"";
}

Scenario loadScenario(const std::string& path, const std::vector<std::string>& overrides, OverrideStyle style) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw InputError(path + ": scenario file not found");
  toml::table root;
  try {
    root = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    throw InputError::at(path, long(e.source().begin.line), "", std::string("not valid TOML: ") +
                                                                     std::string(e.description()));
  }
  std::map<std::string, std::string> given;  // key -> "--set key=value", as the user wrote it
  for (const auto& o : overrides) given[applyOverride(root, o, style)] = overrideName(o, style);

  Reader r(root, path, "", &given);
  const Input in{root, r, path, given};
  Scenario s;
  s.path = path;
  s.title = r.string("title", "");
  for (const ScenarioKey* k : scenarioKeys())  // every section a key is declared in ([damping] too)
    if (const std::string p = k->path; p.find('.') != std::string::npos) r.markSection(p.substr(0, p.find('.')));
  readGeometry(in, s);
  readPacking(in, s);
  readMaterial(in, s);  // now: mistakes surface before any long work
  readDem(in, s);
  readLoading(in, s);
  readFem(in, s);
  readCalibrationSection(in, s);
  readOutput(in, s);
  for (const ScenarioKey* k : contributorKeys()) s.contributorKeys[k->path] = r.number(k->path);

  r.rejectUnknown();
  return s;
}

namespace {
std::string firstDifference(const toml::table& a, const toml::table& b, const std::string& prefix,
                            const std::vector<std::string>& mayChange) {
  std::set<std::string> keys;
  for (const auto& [k, v] : a) keys.insert(std::string(k.str()));
  for (const auto& [k, v] : b) keys.insert(std::string(k.str()));
  for (const std::string& k : keys) {
    const std::string path = prefix.empty() ? k : prefix + "." + k;
    if (std::find(mayChange.begin(), mayChange.end(), path) != mayChange.end()) continue;
    const toml::node* x = a.get(k);
    const toml::node* y = b.get(k);
    if (!x || !y) return path;
    if (x->is_table() && y->is_table()) {
      if (std::string d = firstDifference(*x->as_table(), *y->as_table(), path, mayChange); !d.empty()) return d;
      continue;
    }
    std::ostringstream sx, sy;  // values compared as TOML writes them
    x->visit([&](const auto& v) { sx << v; });
    y->visit([&](const auto& v) { sy << v; });
    if (sx.str() != sy.str()) return path;
  }
  return "";
}
}  // namespace

std::string changedScenarioKey(const std::string& textA, const std::vector<std::string>& overridesA,
                               const std::string& textB, const std::vector<std::string>& overridesB,
                               const std::vector<std::string>& mayChange) {
  const auto tableOf = [](const std::string& text, const std::vector<std::string>& overrides) {
    toml::table t;
    try {
      t = toml::parse(text);
    } catch (const toml::parse_error& e) {
      throw InputError(std::string("not valid TOML: ") + std::string(e.description()));
    }
    for (const auto& o : overrides) applyOverride(t, o, OverrideStyle::CommandLine);
    return t;
  };
  return firstDifference(tableOf(textA, overridesA), tableOf(textB, overridesB), "", mayChange);
}

std::vector<const ScenarioKey*> scenarioKeys() {
  std::vector<const ScenarioKey*> keys{&kTitleKey};
  for (auto section : {geometryKeys, packingKeys, materialKeys, demKeys, loadingKeys, femKeys, calibrationKeys,
                       outputKeys})
    for (const ScenarioKey& k : section()) keys.push_back(&k);
  for (const ScenarioKey* k : contributorKeys()) keys.push_back(k);
  return keys;
}

namespace scenario_input {
const ScenarioKey* findScenarioKey(const std::string& path) {
  static const std::map<std::string, const ScenarioKey*> byPath = [] {
    std::map<std::string, const ScenarioKey*> m;
    for (const ScenarioKey* k : scenarioKeys())
      if (!m.emplace(k->path, k).second) throw std::logic_error(std::string("scenario key declared twice: ") + k->path);
    return m;
  }();
  const auto it = byPath.find(path);
  return it == byPath.end() ? nullptr : it->second;
}
}  // namespace scenario_input

namespace {

std::string numberText(double x) {
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  return fmt::format("{:g}", x);
}

// One row: key, unit, what is accepted, default, doc.
std::string keyRow(const ScenarioKey& k) {
  const std::string path = k.path, name = path.substr(path.rfind('.') + 1);
  std::string unit, accepted, byDefault = k.shown ? k.shown : numberText(k.byDefault);
  if (k.numeric()) {
    unit = k.unit;
    const KeyRange& r = k.range;
    accepted = std::isinf(r.lo) && std::isinf(r.hi)
                   ? "any"
                   : fmt::format("{}{}, {}{}", r.loOpen ? "(" : "[", numberText(r.lo), numberText(r.hi),
                                 r.hiOpen ? ")" : "]");
    if (k.type == KeyType::Integer) accepted = "integer in " + accepted;
  } else {
    accepted = k.unit;
  }
  std::string doc;
  for (const char* c = k.doc; *c; ++c) doc += *c == '|' ? std::string("\\|") : std::string(1, *c);  // not a cell's end
  return fmt::format("| `{}` | {} | {} | {} | {} |\n", name, unit, accepted, byDefault, doc);
}

}  // namespace

std::string declaredKeysTable(const std::string& section, bool alone) {
  std::vector<std::string> sections;  // in declaration order
  std::map<std::string, std::vector<const ScenarioKey*>> keysOf;
  for (const ScenarioKey* k : scenarioKeys()) {
    const std::string sec = k->section();
    const bool wanted = section.empty() || (section == "top" ? sec.empty()
                                                             : sec == section || (!alone && sec.rfind(section + ".", 0) == 0));
    if (!wanted) continue;
    if (!keysOf.count(sec)) sections.push_back(sec);
    keysOf[sec].push_back(k);
  }
  if (sections.empty()) {
    std::set<std::string> all;
    for (const ScenarioKey* k : scenarioKeys()) all.insert(k->section().substr(0, k->section().find('.')));
    std::string names = "top";
    for (const std::string& a : all)
      if (!a.empty()) names += ", " + a;
    throw InputError("demix keys " + section + ": no key is declared in [" + section + "]; the sections are " + names);
  }
  std::string out;
  for (const std::string& sec : sections) {
    const ScenarioKey* table = findScenarioKey(sec);
    const std::string title = sec.empty() ? "top level" : table && table->type == KeyType::Tables ? "[[" + sec + "]]" : "[" + sec + "]";
    if (!out.empty()) out += "\n";
    out += "| **" + title + "** | unit | accepted | default | what |\n|---|---|---|---|---|\n";
    for (const ScenarioKey* k : keysOf[sec]) out += keyRow(*k);
  }
  return out;
}

const char* loadingTestName(LoadingTest t) {
  for (const auto& [test, name] : kLoadingTests)
    if (test == t) return name;
  return "";
}

CalibrationPacking calibrationPacking(const Scenario& s) {
  CalibrationPacking c;
  c.interactionRange = s.interactionRange;
  if (s.packing.rmin > 0) c.radiusRatio = s.packing.rmax / s.packing.rmin;
  else if (s.assemblyFile.empty()) c.radiusRatio = s.packing.radiusRatio;
  return c;
}

namespace {

// A calibration file, read by key: numbers with the file and line in every
// message, and the check that it belongs to the scenario's packing.
class CalibrationReader {
 public:
  explicit CalibrationReader(const std::string& path) : path_(path) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) throw InputError(path + ": calibration file not found");
    try {
      root_ = toml::parse_file(path);
    } catch (const toml::parse_error& e) {
      throw InputError::at(path, long(e.source().begin.line), "", "not valid TOML: " + std::string(e.description()));
    }
  }
  /// nullopt if absent, InputError (file, line, key) if not one `ok` accepts.
  std::optional<double> number(const std::string& key, bool (*ok)(double), const char* expected) const {
    const toml::node* n = root_.at_path(key).node();
    if (!n) return std::nullopt;
    const auto v = n->value<double>();
    if (!v || !std::isfinite(*v) || !ok(*v)) throw InputError::at(path_, long(n->source().begin.line), key, expected);
    return v;
  }
  double required(const std::string& key, bool (*ok)(double), const char* expected) const {
    const auto v = number(key, ok, expected);
    if (!v) throw InputError::at(path_, 0, key, "missing in the calibration file");
    return *v;
  }
  /// The packing the parameters were identified on (radius ratios within 2 %:
  /// rmin and rmax are often given rounded). `what` says what belongs to it.
  void belongsTo(const CalibrationPacking& packing, const char* what) const {
    auto check = [&](const char* key, double scenarioValue, double tolerance, const char* name) {
      if (!(scenarioValue > 0)) return;  // not known before padding: nothing to compare
      const auto v = number(std::string("packing.") + key, [](double x) { return x > 0; }, "expected a positive number");
      if (v && std::abs(*v - scenarioValue) > tolerance * *v)
        throw InputError(fmt::format("{} belongs to {} = {:g} ({} identified with it), but this scenario has {:g}; "
                                     "identify them again with demix calibrate, or use {:g}",
                                     path_, name, *v, what, scenarioValue, *v));
    };
    check("interaction_range", packing.interactionRange, 1e-9, "packing.interaction_range");
    check("radius_ratio", packing.radiusRatio, 0.02, "Rmax / Rmin");
  }

 private:
  std::string path_;
  toml::table root_;
};

bool anyNumber(double) { return true; }
bool nonNegative(double v) { return v >= 0; }

}  // namespace

void readCalibration(const std::string& path, MaterialSection& into, const CalibrationPacking& packing,
                     std::vector<std::string>* warnings) {
  const CalibrationReader file(path);
  for (auto [key, field] : {std::pair{"material.alpha", &into.alpha}, {"material.beta", &into.beta},
                            {"material.gamma", &into.gamma}})
    *field = file.required(key, anyNumber, "expected a finite number");
  file.belongsTo(packing, "its alpha, beta, gamma were");
  // Identified strengths replace the scenario's (its first guesses).
  auto strength = [&](const char* key) {
    return file.number(std::string("material.") + key, nonNegative, "expected a finite, non-negative number");
  };
  // A value the scenario (or --set) gives and the file replaces is said, so
  // that a change that cannot take effect does not pass unnoticed.
  auto replace = [&](const char* key, std::optional<double>& field) {
    const auto identified = strength(key);
    if (!identified || !into.tensileStrength) return;
    // A copy rounded to four digits is the same value; a real change warns.
    if (warnings && field && std::abs(*field - *identified) > 1e-3 * std::abs(*identified))
      warnings->push_back(fmt::format("material.{} = {:g} is replaced by {:g}, identified in {} (remove "
                                      "material.calibration to choose it)",
                                      key, *field, *identified, path));
    field = *identified;
  };
  replace("cohesion", into.cohesion);
  replace("softening", into.softening);
  replace("tensile_strength", into.tensileStrength);
}

void readBondCalibration(const std::string& path, FeBondSpec& into, const CalibrationPacking& packing) {
  const CalibrationReader file(path);
  into.interactionFactor =
      file.required("bond.interaction_factor", [](double v) { return v > 1 && v <= 10; }, "expected a value in (1, 10]");
  into.slipStiffness = file.required("bond.slip_stiffness", [](double v) { return v > 0; }, "expected a positive number [Pa/m]");
  into.calibratedDiameter = file.required("bond.diameter", [](double v) { return v > 0; }, "expected a positive number [m]");
  file.belongsTo(packing, "its lambda_a was");
}

double targetElementSize(const Scenario& s) {
  const auto& g = s.geometry;
  if (g.elementSize > 0) return g.elementSize;
  if (g.tetsPerEdge > 0) return g.spec.referenceLength() / g.tetsPerEdge;
  if (s.packing.rmin > 0)  // mean diameter x edge_to_diameter
    return s.packing.edgeToDiameter * (s.packing.rmin + s.packing.rmax);
  return g.spec.referenceLength() / 4;
}

}  // namespace demix
