#include "demix/io/scenario.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <optional>
#include <map>
#include <set>
#include <toml++/toml.h>
#include <fmt/format.h>

#include "demix/core/error.hpp"

namespace demix {

namespace {

// Reads typed values by dotted key, remembers which keys were read, and
// rejects the rest at the end: one message per mistake, with its line.
class Reader {
 public:
  /// `overrides`: key -> "--set key=value" for the keys given on the command
  /// line, so that their mistakes are blamed on --set, not on the file.
  Reader(const toml::table& root, std::string file, std::string prefix = "",
         const std::map<std::string, std::string>* overrides = nullptr)
      : root_(root), file_(std::move(file)), prefix_(std::move(prefix)), overrides_(overrides) {}

  bool has(const std::string& key) const { return bool(root_.at_path(key).node()); }

  double number(const std::string& key, double def, double lo, double hi, bool loOpen = false,
                bool hiOpen = false) {
    const toml::node* n = take(key);
    if (!n) return def;
    double v;
    if (auto f = n->as_floating_point()) v = f->get();
    else if (auto i = n->as_integer()) v = double(i->get());
    else fail(n, key, "expected a number");
    bool ok = (loOpen ? v > lo : v >= lo) && (hiOpen ? v < hi : v <= hi);
    if (!ok) fail(n, key, "expected a value in " + range(lo, hi, loOpen, hiOpen) + ", got " + toml_value(v));
    return v;
  }

  std::int64_t integer(const std::string& key, std::int64_t def, std::int64_t lo, std::int64_t hi) {
    const toml::node* n = take(key);
    if (!n) return def;
    auto i = n->as_integer();
    if (!i) fail(n, key, "expected an integer");
    if (i->get() < lo || i->get() > hi)
      fail(n, key, "expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
                       std::to_string(i->get()));
    return i->get();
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
      Reader sub(*el.as_table(), file_, prefix_ + key + "[" + std::to_string(++k) + "].", overrides_);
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

  /// Mark a key as read (for arrays handled by the caller).
  void markUsed(const std::string& key) { used_.insert(key); }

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
    auto n = root_.at_path(key).node();
    if (n) used_.insert(key);
    return n;
  }

  void walk(const toml::table& t, const std::string& prefix) const {
    for (const auto& [k, v] : t) {
      std::string key = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
      if (!used_.count(key)) {
        std::string hint = prefix.empty() ? "unknown section or key" : "unknown key in [" + prefix + "]";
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
  static std::string range(double lo, double hi, bool lo_open, bool hi_open) {
    auto f = [](double x) { return x >= 1e300 ? std::string("inf") : toml_value(x); };
    return std::string(lo_open ? "(" : "[") + f(lo) + ", " + f(hi) + (hi_open ? ")" : "]");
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
  const std::map<std::string, std::string>* overrides_;
  std::set<std::string> used_;
};

// Apply "a.b.c=value" over the parsed table; returns the key.
std::string applyOverride(toml::table& root, const std::string& assignment) {
  auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError("--set " + assignment + ": expected KEY=VALUE, like geometry.tets_per_edge=5");
  auto trim = [](std::string t) {
    const auto b = t.find_first_not_of(" \t"), e = t.find_last_not_of(" \t");
    return b == std::string::npos ? std::string() : t.substr(b, e - b + 1);
  };
  std::string key = trim(assignment.substr(0, eq)), value = trim(assignment.substr(eq + 1));
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + value, std::string_view("--set " + assignment));
  } catch (const toml::parse_error& e) {
    throw InputError("--set " + assignment + ": the value is not valid TOML (quote strings: key=\"text\")");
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
    if (!t) throw InputError("--set " + assignment + ": '" + part + "' is a value, not a section");
    start = dot + 1;
  }
}

constexpr double kInf = 1e300;
constexpr double kDeg = std::numbers::pi / 180;  // angles are given in degrees

// loading.test: the one table of names.
constexpr std::pair<LoadingTest, const char*> kLoadingTests[] = {{LoadingTest::Compression, "compression"},
                                                                 {LoadingTest::Tension, "tension"},
                                                                 {LoadingTest::Shear, "shear"},
                                                                 {LoadingTest::Zones, "zones"}};

}  // namespace

Scenario loadScenario(const std::string& path, const std::vector<std::string>& overrides) {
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
  std::map<std::string, std::string> given;  // key -> "--set key=value"
  for (const auto& o : overrides) given[applyOverride(root, o)] = "--set " + o;

  Reader r(root, path, "", &given);
  // Every path key resolves the same way: against the scenario file's
  // folder when written in the file, against the working directory when
  // given with --set (as the shell's other arguments are).
  auto pathKey = [&](const std::string& key, const std::string& def = "") {
    fs::path p(r.string(key, def));
    if (p.is_relative() && !given.count(key)) p = fs::path(path).parent_path() / p;
    return p.lexically_normal().string();
  };
  Scenario s;
  s.path = path;
  s.title = r.string("title", "");
  for (const char* sec : {"geometry", "packing", "material", "dem", "loading", "fem", "calibration", "output"})
    r.markSection(sec);

  // [geometry]
  auto& g = s.geometry;
  g.shape = r.string("geometry.shape", "box", {"box", "cylinder", "notched_plate", "beam", "mesh_file"});
  if (g.shape == "box" || g.shape == "beam") {
    g.spec.kind = ShapeKind::Box;
    g.spec.size = r.positiveVec3("geometry.size", g.shape == "beam" ? Vec3(1.3, 0.15, 0.2) : Vec3(0.1, 0.1, 0.2));
  } else if (g.shape == "cylinder") {
    g.spec.kind = ShapeKind::Cylinder;
    g.spec.diameter = r.number("geometry.diameter", 0.16, 0, kInf, true);
    g.spec.length = r.number("geometry.length", 0.32, 0, kInf, true);
  } else if (g.shape == "notched_plate") {
    g.spec.kind = ShapeKind::NotchedPlate;
    g.spec.width = r.number("geometry.width", 0.2, 0, kInf, true);
    g.spec.height = r.number("geometry.height", 0.2, 0, kInf, true);
    g.spec.thickness = r.number("geometry.thickness", 0.05, 0, kInf, true);
    g.spec.notchDepth = r.number("geometry.notch_depth", 0.025, 0, 0.5 * g.spec.width, true, true);
    g.spec.notchWidth = r.number("geometry.notch_width", 0.005, 0, g.spec.height, true, true);
  } else {
    if (!r.has("geometry.file"))
      r.fail(root.at_path("geometry.shape").node(), "geometry.file", "shape = \"mesh_file\" needs the key file = \"path.msh\"");
    g.meshFile = pathKey("geometry.file");
  }
  if (g.shape != "mesh_file") {
    if (r.has("geometry.element_size") && r.has("geometry.tets_per_edge"))
      r.fail(root.at_path("geometry.tets_per_edge").node(), "geometry.tets_per_edge",
             "give either element_size or tets_per_edge, not both");
    g.elementSize = r.number("geometry.element_size", 0, 0, kInf, true);
    g.tetsPerEdge = int(r.integer("geometry.tets_per_edge", 0, 1, 1000));
  }

  // [packing]
  auto& p = s.packing;
  bool hasMin = r.has("packing.rmin"), hasMax = r.has("packing.rmax");
  if (hasMin != hasMax)
    r.fail(root.at_path(hasMin ? "packing.rmin" : "packing.rmax").node(), hasMin ? "packing.rmax" : "packing.rmin",
           "give both rmin and rmax, or neither (then they follow the mesh)");
  p.rmin = r.number("packing.rmin", 0, 0, kInf, true);
  p.rmax = r.number("packing.rmax", 0, 0, kInf, true);
  if (hasMin && p.rmin >= p.rmax)
    r.fail(root.at_path("packing.rmin").node(), "packing.rmin", "rmin must be smaller than rmax");
  p.radiusRatio = r.number("packing.radius_ratio", 3.0, 1, 100, true);
  p.edgeToDiameter = r.number("packing.edge_to_diameter", 4.0, 0, 100, true);
  p.overlapTolerance = r.number("packing.overlap_tolerance", 1e-4, 0, 0.1, true);
  p.seed = std::uint64_t(r.integer("packing.seed", 1, 0, std::numeric_limits<std::int64_t>::max()));
  p.maxFillPasses = int(r.integer("packing.max_fill_passes", 12, 1, 1000));
  s.interactionRange = r.number("packing.interaction_range", 1.2, 1.0, 3.0);
  if (r.has("packing.assembly")) s.assemblyFile = pathKey("packing.assembly");

  // [material]: read now so that mistakes surface before any long work.
  auto& m = s.material;
  if (r.has("material.density")) m.density = r.number("material.density", 0, 0, kInf, true);
  if (r.has("material.young_modulus")) m.youngModulus = r.number("material.young_modulus", 0, 0, kInf, true);
  if (r.has("material.poisson_ratio")) m.poissonRatio = r.number("material.poisson_ratio", 0, -1, 0.5, true, true);
  for (auto [key, field] : {std::pair{"material.alpha", &m.alpha}, {"material.beta", &m.beta}, {"material.gamma", &m.gamma}})
    if (r.has(key)) *field = r.number(key, 0, -kInf, kInf);
  if (r.has("material.calibration")) {
    if (m.alpha || m.beta || m.gamma)
      r.fail(root.at_path("material.calibration").node(), "material.calibration",
             "give alpha, beta, gamma or a calibration file, not both");
    m.calibration = pathKey("material.calibration");
  }

  if (r.allOrNone({"material.tensile_strength", "material.cohesion", "material.friction_angle",
                   "material.contact_friction_angle", "material.softening"},
                  "fracture needs all of tensile_strength, cohesion, friction_angle, contact_friction_angle, softening")) {
    m.tensileStrength = r.number("material.tensile_strength", 0, 0, kInf);
    m.cohesion = r.number("material.cohesion", 0, 0, kInf);
    m.frictionAngle = kDeg * r.number("material.friction_angle", 0, 0, 90, false, true);
    m.contactFrictionAngle = kDeg * r.number("material.contact_friction_angle", 0, 0, 90, false, true);
    m.softening = r.number("material.softening", 0, 0, kInf, true);
  }
  if (r.allOrNone({"material.strain_rate_threshold", "material.strain_rate_break", "material.strain_rate_slopes",
                   "material.strain_rate_filter"},
                  "the strain-rate law needs strain_rate_threshold, strain_rate_break, strain_rate_slopes, "
                  "strain_rate_filter")) {
    if (!m.tensileStrength)
      r.fail(root.at_path("material.strain_rate_threshold").node(), "material.strain_rate_threshold",
             "the strain-rate law scales T and C0: give the concrete law's keys too");
    auto& law = m.strainRate;
    law.enabled = true;
    law.threshold = r.number("material.strain_rate_threshold", 1, 0, kInf, true);
    law.breakRate = r.number("material.strain_rate_break", 10, 0, kInf, true);
    if (law.breakRate <= law.threshold)
      r.fail(root.at_path("material.strain_rate_break").node(), "material.strain_rate_break",
             "must be larger than strain_rate_threshold");
    const toml::node* sn = root.at_path("material.strain_rate_slopes").node();
    r.markUsed("material.strain_rate_slopes");
    const toml::array* arr = sn->as_array();
    std::optional<double> low, high;
    if (arr && arr->size() == 2) {
      low = (*arr)[0].value<double>();
      high = (*arr)[1].value<double>();
    }
    auto slope = [](const std::optional<double>& x) { return x && *x >= 0 && std::isfinite(*x); };
    if (!slope(low) || !slope(high))
      r.fail(sn, "material.strain_rate_slopes", "expected two finite, non-negative slopes [low, high] of log(DIF) against log(rate)");
    law.slopeLow = *low;
    law.slopeHigh = *high;
    law.filter = r.number("material.strain_rate_filter", 0.01, 0, 1, true);
  }
  if (!m.calibration.empty()) {
    try {
      readCalibration(m.calibration, m, calibrationPacking(s));
    } catch (const InputError& e) {  // named from the scenario's side too: which key brought the file in
      r.fail(root.at_path("material.calibration").node(), "material.calibration", e.what());
    }
  }

  // [dem]
  s.dem.timeStep = r.number("dem.time_step", 0, 0, kInf);
  s.dem.timeStepSafety = r.number("dem.time_step_safety", 0.5, 0, 1, true);

  // [loading]
  auto& L = s.loading;
  {
    std::vector<std::string> names;
    for (const auto& [test, name] : kLoadingTests) names.push_back(name);
    const std::string chosen = r.string("loading.test", "", names);
    for (const auto& [test, name] : kLoadingTests)
      if (chosen == name) L.test = test;
  }
  auto axisOf = [&](const std::string& key, const std::string& def) {
    return r.string(key, def, {"x", "y", "z"})[0] - 'x';
  };
  L.axis = axisOf("loading.axis", "z");
  L.shearDirection = axisOf("loading.shear_direction", L.axis == 0 ? "y" : "x");
  if (L.shearDirection == L.axis)
    r.fail(root.at_path("loading.shear_direction").node(), "loading.shear_direction",
           "must differ from loading.axis (the normal of the sheared faces)");
  L.strain = r.number("loading.strain", 1e-4, 0, 0.1, true);
  L.duration = r.number("loading.duration", 0, 0, kInf);
  L.transits = r.number("loading.transits", 20, 1, 1e4);
  L.hold = r.number("loading.hold", 0, 0, 100);
  L.zoneThickness = r.number("loading.zone_thickness", 0, 0, kInf);
  // Zones, platens and FE drives each name their series.csv columns: one name, one owner.
  std::set<std::string> loadNames;
  auto uniqueLoadName = [&](Reader& z, const toml::node& el, const std::string& name) {
    if (!loadNames.insert(name).second)
      z.fail(el.as_table()->get("name"), "name",
             "the name '" + name + "' is already used by another zone, platen or FE drive (their series.csv columns "
             "would clash)");
  };
  if (const toml::node* zn = root.at_path("loading.zone").node()) {
    r.markUsed("loading.zone");
    const toml::array* arr = zn->as_array();
    if (!arr || !arr->is_array_of_tables()) r.fail(zn, "loading.zone", "expected [[loading.zone]] tables");
    int k = 0;
    for (const auto& el : *arr) {
      const std::string prefix = "loading.zone[" + std::to_string(++k) + "].";
      Reader z(*el.as_table(), path, prefix, &given);
      ZoneSpec spec;
      spec.source = path;
      if (!z.has("name")) z.fail(&el, "name", "each zone needs a name");
      spec.name = z.string("name", "");
      uniqueLoadName(z, el, spec.name);
      const bool face = z.has("face"), group = z.has("group");
      if (face == group) z.fail(&el, "face", "give either face = \"xmin\" ... \"zmax\" or group = \"<physical group>\"");
      // One face, or several (an array): the union of their slabs moves as one.
      if (const toml::node* fn = el.as_table()->get("face"); fn && fn->is_array()) {
        z.markUsed("face");
        std::set<std::string> seen;
        for (const auto& f : *fn->as_array()) {
          const auto name = f.value<std::string>();
          if (!name || !std::set<std::string>{"xmin", "xmax", "ymin", "ymax", "zmin", "zmax"}.count(*name) ||
              !seen.insert(*name).second)
            z.fail(fn, "face", "expected an array of different faces among \"xmin\" ... \"zmax\"");
          spec.face += (spec.face.empty() ? "" : "+") + *name;
        }
        if (spec.face.empty()) z.fail(fn, "face", "expected at least one face");
      } else {
        spec.face = z.string("face", "", {"xmin", "xmax", "ymin", "ymax", "zmin", "zmax"});
      }
      spec.group = z.string("group", "");
      spec.thickness = z.number("thickness", 0, 0, kInf, true);
      if (!z.has("thickness") && face) z.fail(&el, "thickness", "a face zone needs its thickness [m]");
      const bool disp = z.has("displacement"), vel = z.has("velocity");
      if (disp && vel) z.fail(&el, "velocity", "give displacement or velocity, not both");
      spec.velocityMode = vel;
      spec.displacement = vel ? z.vec3("velocity", Vec3::Zero()) : z.vec3("displacement", Vec3::Zero());
      const std::string comps = z.string("components", "xyz");
      if (comps.empty() || comps.find_first_not_of("xyz") != std::string::npos)
        z.fail(el.as_table()->get("components"), "components", "expected letters among x, y, z, like \"z\" or \"xyz\"");
      for (int a = 0; a < 3; ++a) spec.imposed[a] = comps.find(char('x' + a)) != std::string::npos;
      spec.duration = z.number("ramp", 0, 0, kInf);
      spec.start = z.number("start", 0, 0, kInf);
      if (z.has("force")) {
        spec.force = z.vec3("force", Vec3::Zero());
        std::string fc;
        for (int a = 0; a < 3; ++a)
          if (spec.force[a] != 0) fc += char('x' + a);
        fc = z.string("force_components", fc);
        if (fc.empty() || fc.find_first_not_of("xyz") != std::string::npos)
          z.fail(&el, "force_components", "expected letters among x, y, z: the components driven by the force");
        for (int a = 0; a < 3; ++a) spec.forceControlled[a] = fc.find(char('x' + a)) != std::string::npos;
        // The force may rise on its own schedule while other components are imposed later.
        spec.forceDuration = z.number("force_ramp", -1, 0, kInf);
        spec.forceStart = z.number("force_start", -1, 0, kInf);
        spec.stroke = z.number("stroke", 0, 0, kInf);
        // Force first, then imposed motion: Nooru-Mohamed's top frame is free
        // (zero normal force) while the shear rises, then pulled.
        spec.forceUntil = z.number("force_until", -1, 0, kInf);
        bool handed = false;
        for (int a = 0; a < 3; ++a) handed = handed || (spec.forceControlled[a] && spec.imposed[a]);
        if (spec.forceUntil >= 0 && !handed)
          z.fail(el.as_table()->get("force_until"), "force_until",
                 "force_until hands a component from the force to the imposed motion: list it in both "
                 "force_components and components");
      }
      if (!z.has("force") && z.has("force_until"))
        z.fail(el.as_table()->get("force_until"), "force_until", "force_until ends a zone's force control: give its force too");
      if (!z.has("force") && z.has("stroke"))
        z.fail(el.as_table()->get("stroke"), "stroke", "end stops limit a force-driven zone: give its force too");
      if (const toml::node* wn = el.as_table()->get("within")) {
        z.markUsed("within");
        const toml::array* w = wn->as_array();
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
        auto lo = corner(0), hi = corner(1);
        if (!lo || !hi) z.fail(wn, "within", "expected a box [[xmin, ymin, zmin], [xmax, ymax, zmax]] of finite numbers [m]");
        Box3 b;
        b.lo = *lo;
        b.hi = *hi;
        spec.within = b;
      }
      z.rejectUnknown();
      L.zones.push_back(spec);
    }
  }
  if (const toml::node* pn = root.at_path("loading.platen").node()) {
    r.markUsed("loading.platen");
    const toml::array* arr = pn->as_array();
    if (!arr || !arr->is_array_of_tables()) r.fail(pn, "loading.platen", "expected [[loading.platen]] tables");
    int k = 0;
    for (const auto& el : *arr) {
      Reader z(*el.as_table(), path, "loading.platen[" + std::to_string(++k) + "].", &given);
      Platen w;
      if (!z.has("name")) z.fail(&el, "name", "each platen needs a name");
      w.name = z.string("name", "");
      uniqueLoadName(z, el, w.name);
      if (!z.has("point") || !z.has("normal")) z.fail(&el, "point", "a platen needs a point and a normal (towards the sample)");
      w.point = z.vec3("point", Vec3::Zero());
      w.normal = z.vec3("normal", Vec3::UnitZ());
      if (!(w.normal.norm() > 0)) z.fail(el.as_table()->get("normal"), "normal", "expected a non-zero vector");
      w.velocity = z.vec3("velocity", Vec3::Zero());
      w.ramp = z.number("ramp", 0, 0, kInf);
      w.touch = z.boolean("touch", true);
      const double phi = z.number("friction_angle", m.contactFrictionAngle ? *m.contactFrictionAngle / kDeg : 0.0, 0, 90,
                                  false, true);
      w.tanFriction = std::tan(phi * kDeg);
      z.rejectUnknown();
      L.platens.push_back(std::move(w));
    }
  }
  if (L.test == LoadingTest::Zones) {
    if (L.zones.empty() && L.platens.empty() && !root.at_path("fem").node())
      r.fail(root.at_path("loading.test").node(), "loading.zone",
             "test = \"zones\" needs at least one [[loading.zone]], [[loading.platen]] or FE part");
    if (!(L.duration > 0))
      r.fail(root.at_path("loading.test").node(), "loading.duration", "test = \"zones\" needs the run's duration [s]");
  } else if (!L.zones.empty() || !L.platens.empty()) {
    const char* key = L.zones.empty() ? "loading.platen" : "loading.zone";
    r.fail(root.at_path(key).node(), key, "zones and platens are used with test = \"zones\"");
  }

  L.gravity = r.vec3("loading.gravity", Vec3::Zero());
  // Loads that can never act: valid, but surely not meant.
  for (const auto& z : L.zones)
    if (L.duration > 0 && z.start >= L.duration)
      s.warnings.push_back(fmt::format("{}: zone '{}' starts at {:g} s, at or after the end of the run "
                                       "(loading.duration = {:g} s): it holds its DEs still and never moves",
                                       path, z.name, z.start, L.duration));
  for (const auto& w : L.platens)
    if (w.velocity.dot(w.normal) < 0)
      s.warnings.push_back(fmt::format("{}: platen '{}' moves away from the sample (its velocity points against its "
                                       "normal, which points towards the sample): it will never push it",
                                       path, w.name));

  // [fem]
  FemSection& fem = s.fem;
  fem.damping = r.number("fem.damping", 0, 0, kInf);
  if (r.has("fem.contact_friction_angle"))
    fem.contactFrictionAngle = r.number("fem.contact_friction_angle", 0, 0, 90, false, true) * kDeg;
  r.forEachTable("fem.material", [&](Reader& z, const toml::node& el) {
    FeMaterial mat;
    if (!z.has("name")) z.fail(&el, "name", "each FE material needs a name");
    mat.name = z.string("name", "");
    for (const char* key : {"density", "young_modulus", "poisson_ratio"})
      if (!z.has(key)) z.fail(&el, key, "FE material '" + mat.name + "' needs density, young_modulus and poisson_ratio");
    mat.density = z.number("density", 0, 0, kInf, true);
    mat.young = z.number("young_modulus", 0, 0, kInf, true);
    mat.poisson = z.number("poisson_ratio", 0, -1, 0.5, true, true);
    mat.yield = z.number("yield_stress", 0, 0, kInf);
    mat.tangent = z.number("tangent_modulus", 0, 0, mat.young, false, true);
    mat.failureStrain = z.number("failure_strain", 0, 0, kInf);
    if (mat.tangent > 0 && !(mat.yield > 0)) z.fail(&el, "yield_stress", "a tangent_modulus needs a yield_stress");
    fem.materials.push_back(mat);
  });
  std::set<std::string> names;  // of FE parts, drives and probes: each used once
  auto needName = [&](Reader& z, const toml::node& el, const char* what) {
    if (!z.has("name")) z.fail(&el, "name", std::string("each ") + what + " needs a name");
    const std::string name = z.string("name", "");
    if (!names.insert(std::string(what == std::string("drive") || what == std::string("probe") ? what : "part") + ":" + name).second)
      z.fail(el.as_table()->get("name"), "name", std::string("the name '") + name + "' is used twice");
    return name;
  };
  auto needMaterial = [&](Reader& z, const toml::node& el) {
    const std::string m = z.string("material", "");
    for (const FeMaterial& x : fem.materials)
      if (x.name == m) return m;
    z.fail(z.has("material") ? el.as_table()->get("material") : &el, "material",
           "expected the name of a [[fem.material]]" + (m.empty() ? std::string() : ", got \"" + m + "\""));
  };
  r.forEachTable("fem.bar", [&](Reader& z, const toml::node& el) {
    FeBarSpec b;
    b.name = needName(z, el, "bar");
    b.material = needMaterial(z, el);
    b.points = z.points("points");
    if (b.points.size() < 2) z.fail(el.as_table()->get("points"), "points", "a bar needs at least two points");
    b.diameter = z.number("diameter", 0, 0, kInf, true);
    if (!z.has("diameter")) z.fail(&el, "diameter", "a bar needs its diameter [m]");
    b.elementSize = z.number("element_size", 0, 0, kInf, true);
    if (!z.has("element_size")) z.fail(&el, "element_size", "a bar needs its element length [m]");
    b.rings = int(z.integer("fibre_rings", 4, 1, 64));
    b.sectors = int(z.integer("fibre_sectors", 8, 3, 256));
    fem.bars.push_back(b);
  });
  r.forEachTable("fem.solid", [&](Reader& z, const toml::node& el) {
    FeSolidSpec sp;
    sp.name = needName(z, el, "FE solid");
    sp.material = needMaterial(z, el);
    sp.rigid = z.boolean("rigid", false);
    const std::string shape = z.string("shape", "box", {"box", "cylinder", "half_cylinder", "mesh_file"});
    if (shape == "mesh_file") {
      if (!z.has("file")) z.fail(&el, "file", "shape = \"mesh_file\" needs file = \"path.msh\"");
      fs::path f(z.string("file", ""));
      if (f.is_relative()) f = fs::path(path).parent_path() / f;
      sp.meshFile = f.lexically_normal().string();
    } else {
      sp.shape.kind = shape == "box" ? ShapeKind::Box : shape == "cylinder" ? ShapeKind::Cylinder : ShapeKind::HalfCylinder;
      sp.shape.structured = true;
      sp.origin = z.vec3("origin", Vec3::Zero());
      sp.rotation = z.vec3("rotation", Vec3::Zero()) * kDeg;
      if (shape == "box") {
        if (!z.has("size")) z.fail(&el, "size", "a box needs its size [dx, dy, dz] [m]");
        sp.shape.size = z.positiveVec3("size", Vec3::Ones());
      } else {
        sp.shape.diameter = z.number("diameter", 0, 0, kInf, true);
        sp.shape.length = z.number("length", 0, 0, kInf, true);
        if (!z.has("diameter") || !z.has("length"))
          z.fail(&el, "diameter", "a (half-)cylinder needs diameter and length [m]");
      }
      if (!z.has("element_size")) z.fail(&el, "element_size", "an FE solid needs its element size [m]");
      sp.elementSize = z.number("element_size", 0, 0, kInf, true);
    }
    sp.velocity = z.vec3("velocity", Vec3::Zero());
    if (z.has("touch")) {
      const Vec3 d = z.vec3("touch", Vec3::Zero());
      if (!(d.norm() > 0)) z.fail(el.as_table()->get("touch"), "touch", "expected a direction towards the sample");
      sp.touch = d;
    }
    fem.solids.push_back(sp);
  });
  auto needPart = [&](Reader& z, const toml::node& el, const char* key, bool barOnly) {
    if (!z.has(key)) z.fail(&el, key, std::string("expected the name of ") + (barOnly ? "a [[fem.bar]]" : "an FE part"));
    const std::string name = z.string(key, "");
    for (const auto& b : fem.bars)
      if (b.name == name) return name;
    if (!barOnly)
      for (const auto& b : fem.solids)
        if (b.name == name) return name;
    z.fail(el.as_table()->get(key), key,
           std::string("no ") + (barOnly ? "[[fem.bar]]" : "[[fem.bar]] or [[fem.solid]]") + " is named '" + name + "'");
  };
  r.forEachTable("fem.drive", [&](Reader& z, const toml::node& el) {
    FeDriveSpec d;
    d.name = needName(z, el, "drive");
    uniqueLoadName(z, el, d.name);
    d.part = needPart(z, el, "part", false);
    d.nodes = z.string("nodes", "all");
    if (z.has("velocity") && z.has("displacement")) z.fail(&el, "displacement", "give velocity or displacement, not both");
    d.displacementMode = z.has("displacement");
    d.velocity = d.displacementMode ? z.vec3("displacement", Vec3::Zero()) : z.vec3("velocity", Vec3::Zero());
    d.ramp = z.number("ramp", 0, 0, kInf);
    if (d.displacementMode && !(d.ramp > 0))
      z.fail(&el, "ramp", "a displacement drive needs a ramp > 0 [s] (reached at once, it would be an infinite velocity)");
    const std::string comps = z.string("components", "xyz");
    if (comps.empty() || comps.find_first_not_of("xyz") != std::string::npos)
      z.fail(el.as_table()->get("components"), "components", "expected letters among x, y, z, like \"y\" or \"xyz\"");
    for (int a = 0; a < 3; ++a) d.axes[a] = comps.find(char('x' + a)) != std::string::npos;
    d.fixRotation = z.boolean("fix_rotation", false);
    fem.drives.push_back(d);
  });
  r.forEachTable("fem.tie", [&](Reader& z, const toml::node& el) {
    FeTieSpec t;
    t.bar = needPart(z, el, "bar", true);
    t.end = z.string("end", "ends", {"first", "last", "ends"});
    t.part = needPart(z, el, "part", false);
    t.tolerance = z.number("tolerance", 0, 0, kInf);
    fem.ties.push_back(t);
  });
  r.forEachTable("fem.probe", [&](Reader& z, const toml::node& el) {
    FeProbeSpec p;
    p.name = needName(z, el, "probe");
    p.part = needPart(z, el, "part", false);
    p.nodes = z.string("nodes", "all");
    if (z.has("at")) p.at = z.vec3("at", Vec3::Zero());
    fem.probes.push_back(p);
  });
  if (!fem.empty() && L.test != LoadingTest::Zones)
    r.fail(root.at_path("fem").node(), "fem", "FE parts are used with loading.test = \"zones\"");

  // Whether a zone, platen or FE drive list has one called `name`.
  auto named = [](const auto& list, const std::string& name) {
    return std::any_of(list.begin(), list.end(), [&](const auto& x) { return x.name == name; });
  };

  // A press stops at failure: [loading] stop_after_peak, watching stop_force.
  L.stopAfterPeak = r.number("loading.stop_after_peak", 0, 0, 1, true, true);
  L.stopForce = r.string("loading.stop_force", "");
  L.stopAbove = r.number("loading.stop_above", 0, 0, kInf);
  if (L.stopAfterPeak > 0 || !L.stopForce.empty() || L.stopAbove > 0) {
    const char* key = L.stopAfterPeak > 0 ? "loading.stop_after_peak"
                      : L.stopAbove > 0   ? "loading.stop_above"
                                          : "loading.stop_force";
    if (L.test != LoadingTest::Zones) r.fail(root.at_path(key).node(), key, "ends a run with test = \"zones\" early");
    if (L.stopForce.empty())
      r.fail(root.at_path(key).node(), "loading.stop_force", "name the FE drive, zone or platen whose force is watched");
    if (!(L.stopAfterPeak > 0))
      r.fail(root.at_path(key).node(), "loading.stop_after_peak",
             "give the fraction of its peak the force falls below when the run ends, in (0, 1)");
    const auto& w = L.stopForce;
    if (!named(L.zones, w) && !named(L.platens, w) && !named(fem.drives, w))
      r.fail(root.at_path("loading.stop_force").node(), "loading.stop_force",
             "no [[fem.drive]], [[loading.zone]] or [[loading.platen]] is named \"" + w + "\"");
  }

  // [calibration]
  s.calibration.tolerance = r.number("calibration.tolerance", 0.005, 0, 0.5, true);
  s.calibration.maxIterations = int(r.integer("calibration.max_iterations", 12, 1, 100));
  s.calibration.compressiveStrength = r.number("calibration.compressive_strength", 0, 0, kInf);
  s.calibration.strengthTolerance = r.number("calibration.strength_tolerance", 0.02, 0, 0.5, true);
  s.calibration.strengthStrain = r.number("calibration.strength_strain", 5e-3, 0, 0.1, true);
  s.calibration.strengthTransits = r.number("calibration.strength_transits", 60, 1, 1e5);
  s.calibration.fractureEnergy = r.number("calibration.fracture_energy", 0, 0, kInf);
  s.calibration.fractureTolerance = r.number("calibration.fracture_energy_tolerance", 0.05, 0, 0.5, true);
  s.calibration.fractureStrain = r.number("calibration.fracture_strain", 1e-3, 0, 0.1, true);
  s.calibration.fractureTransits = r.number("calibration.fracture_transits", 200, 1, 1e5);
  s.calibration.tensileStrength = r.number("calibration.tensile_strength", 0, 0, kInf);
  s.calibration.tensileTolerance = r.number("calibration.tensile_tolerance", 0.03, 0, 0.5, true);
  s.calibration.press = r.string("calibration.press", "");
  s.calibration.crackArea = r.number("calibration.crack_area", 0, 0, kInf, true);
  s.calibration.pull = r.string("calibration.pull", "");
  if (L.test == LoadingTest::Zones && s.calibration.fractureEnergy > 0) {
    // xi on a notched sample: G_f = dissipated energy / the ligament's area.
    const toml::node* n = root.at_path("calibration.fracture_energy").node();
    if (!(s.calibration.crackArea > 0))
      r.fail(n, "calibration.crack_area",
             "a zones run measures G_f over the area the crack runs through: give the ligament's area [m^2]");
    const auto& pull = s.calibration.pull;
    if (pull.empty()) r.fail(n, "calibration.pull", "name the [[loading.zone]] that pulls the sample apart");
    if (!named(L.zones, pull))
      r.fail(root.at_path("calibration.pull").node(), "calibration.pull",
             "no [[loading.zone]] is named \"" + pull + "\"");
    if (s.calibration.tensileStrength > 0)
      r.fail(n, "calibration.fracture_energy",
             "identify xi (a notched sample) and T (the Brazilian test) in two scenarios, not one");
  } else if (s.calibration.crackArea > 0 || !s.calibration.pull.empty()) {
    const char* key = s.calibration.crackArea > 0 ? "calibration.crack_area" : "calibration.pull";
    r.fail(root.at_path(key).node(), key,
           "belongs to xi on a notched sample: loading.test = \"zones\" and calibration.fracture_energy");
  }
  if (s.calibration.tensileStrength > 0) {
    const toml::node* n = root.at_path("calibration.tensile_strength").node();
    if (L.test != LoadingTest::Zones || s.geometry.spec.kind != ShapeKind::Cylinder)
      r.fail(n, "calibration.tensile_strength",
             "T is identified in the Brazilian test: a cylinder (geometry.shape = \"cylinder\") loaded by zones, "
             "platens or FE strips (loading.test = \"zones\")");
    if (s.calibration.press.empty())
      r.fail(n, "calibration.press", "name the FE drive or platen whose peak force P gives sigma_t = 2 P / (pi d L)");
    const auto& press = s.calibration.press;
    if (!named(L.platens, press) && !named(s.fem.drives, press))
      r.fail(root.at_path("calibration.press").node(), "calibration.press",
             "no [[loading.platen]] or [[fem.drive]] is named \"" + press + "\"");
  }
  for (auto [key, target] : {std::pair{"calibration.compressive_strength", s.calibration.compressiveStrength},
                             {"calibration.fracture_energy", s.calibration.fractureEnergy},
                             {"calibration.tensile_strength", s.calibration.tensileStrength}})
    if (target > 0 && !m.tensileStrength)
      r.fail(root.at_path(key).node(), key,
             "identifying T, C0 or xi needs the concrete law: give material.tensile_strength, cohesion, "
             "friction_angle, contact_friction_angle, softening (first guesses of the identified ones)");

  // [output]
  s.output.directory = pathKey("output.directory", s.output.directory);
  s.output.vtk = r.boolean("output.vtk", true);
  s.output.plots = r.boolean("output.plots", true);
  s.output.frames = int(r.integer("output.frames", 10, 0, 100000));
  s.output.samples = int(r.integer("output.samples", 200, 1, 10000000));

  r.rejectUnknown();
  return s;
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

std::string calibrationPackingToml(const Scenario& s) {
  const CalibrationPacking c = calibrationPacking(s);
  std::string t = fmt::format("\n# alpha, beta, gamma belong to these: a scenario with others is refused.\n"
                              "[packing]\ninteraction_range = {}\n", c.interactionRange);
  if (c.radiusRatio > 0) t += fmt::format("radius_ratio = {}  # Rmax / Rmin of the padding\n", c.radiusRatio);
  return t;
}

void readCalibration(const std::string& path, MaterialSection& into, const CalibrationPacking& packing) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw InputError(path + ": calibration file not found");
  toml::table root;
  try {
    root = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    throw InputError::at(path, long(e.source().begin.line), "", "not valid TOML: " + std::string(e.description()));
  }
  // A number of the file: nullopt if absent, InputError (file, line, key) if not one `ok` accepts.
  auto numberAt = [&](const std::string& key, bool (*ok)(double), const char* expected) -> std::optional<double> {
    const toml::node* n = root.at_path(key).node();
    if (!n) return std::nullopt;
    const auto v = n->value<double>();
    if (!v || !std::isfinite(*v) || !ok(*v)) throw InputError::at(path, long(n->source().begin.line), key, expected);
    return v;
  };
  auto any = [](double) { return true; };
  auto positive = [](double v) { return v > 0; };
  auto nonNegative = [](double v) { return v >= 0; };
  for (auto [key, field] : {std::pair{"material.alpha", &into.alpha}, {"material.beta", &into.beta},
                            {"material.gamma", &into.gamma}}) {
    *field = numberAt(key, any, "expected a finite number");
    if (!*field) throw InputError::at(path, 0, key, "missing in the calibration file");
  }
  // The packing the parameters were identified on (radius ratios within 2 %:
  // rmin and rmax are often given rounded).
  auto belongs = [&](const char* key, double scenarioValue, double tolerance, const char* what) {
    if (!(scenarioValue > 0)) return;  // not known before padding: nothing to compare
    const auto v = numberAt(std::string("packing.") + key, positive, "expected a positive number");
    if (v && std::abs(*v - scenarioValue) > tolerance * *v)
      throw InputError(fmt::format("{} belongs to {} = {:g} (its alpha, beta, gamma were identified with it), but this "
                                   "scenario has {:g}; identify them again with demix calibrate, or use {:g}",
                                   path, what, *v, scenarioValue, *v));
  };
  belongs("interaction_range", packing.interactionRange, 1e-9, "packing.interaction_range");
  belongs("radius_ratio", packing.radiusRatio, 0.02, "Rmax / Rmin");
  // Identified strengths replace the scenario's (its first guesses).
  auto strength = [&](const char* key) {
    return numberAt(std::string("material.") + key, nonNegative, "expected a finite, non-negative number");
  };
  if (auto c0 = strength("cohesion"); c0 && into.tensileStrength) into.cohesion = *c0;
  if (auto xi = strength("softening"); xi && into.tensileStrength) into.softening = *xi;
  if (auto t = strength("tensile_strength"); t && into.tensileStrength) into.tensileStrength = *t;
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
