// [loading]
#include "demix/io/scenario/reader.hpp"

namespace demix::scenario_input {

namespace {
const ScenarioKey kKeys[] = {
    {"loading.test", "\"compression\", \"tension\", \"shear\", \"zones\"", "required by run (calibrate: compression)",
     "uniaxial along `axis`, free sides; pure shear imposed on all faces; or the `[[loading.zone]]` list below",
     KeyType::Text},
    {"loading.axis", "\"x\", \"y\", \"z\"", "\"z\"", "loading axis; for shear, the normal of the sheared faces",
     KeyType::Text},
    {"loading.shear_direction", "\"x\", \"y\", \"z\", not `axis`", "\"x\" (or \"y\" when axis is x)",
     "sliding direction in shear", KeyType::Text},
    {"loading.strain", "[-]", 1e-4, {0, 0.1, true}, "imposed strain magnitude: dL/L, or the engineering shear strain"},
    {"loading.duration", "[s]", 0, {0, kInf},
     "ramp; 0: from `transits`. With test = \"zones\": the run's duration, required"},
    {"loading.transits", "[-]", 20, {1, 1e4}, "ramp duration as P-wave transits sqrt(E/rho) over the sample length"},
    {"loading.hold", "[-]", 0, {0, 100}, "time held after the ramp, as a fraction of it"},
    {"loading.zone_thickness", "[m]", 0, {0, kInf}, "thickness of the loaded slabs; 0: 2 Rmax"},
    {"loading.gravity", "[gx, gy, gz]", "none", "[m/s^2], on the DEs and the FE parts", KeyType::Vector},
    {"loading.stop_after_peak", "[-]", 0, {0, 1, true, true},
     "test = \"zones\": end the run, as a press stops at failure, once the force of `stop_force` has stayed below "
     "this fraction of its largest sampled value for 1/50 of the samples (3 at least); summary.json says "
     "`stopped_after_peak`; 0: never", KeyType::Number, "none"},
    {"loading.stop_force", "string", "required with `stop_after_peak`",
     "the `[[fem.drive]]`, `[[loading.zone]]` or `[[loading.platen]]` it watches", KeyType::Text},
    {"loading.stop_above", "[N]", 0, {0, kInf},
     "the stop acts only once that force has exceeded this, so that a contact letting go before the sample is "
     "loaded does not end the run"},
    {"loading.settle.window", "[s]", 0, {0, kInf, true},
     "at least 4 samples (`output.samples` over `duration`) must fall in it; a window as long as the run never ends "
     "it early", KeyType::Number, "required"},
    {"loading.settle.probes", "list of strings", "required", "`[[fem.probe]]` names", KeyType::Texts},
    {"loading.settle.travel", "list of numbers > 0", "required",
     "[m], one per probe: the most it may move over the window", KeyType::Numbers},
    {"loading.settle.components", "letters among x, y, z", "\"xyz\"",
     "the components of the probes' motion that count", KeyType::Text},
    {"loading.zone", "tables", "none",
     "zones of imposed motion or force, for test = \"zones\" (a DE in several belongs to the first)",
     KeyType::Tables},
    {"loading.zone.name", "string", "required", "its series.csv columns `<name>_fx`, `_fy`, `_fz` [N]", KeyType::Text},
    {"loading.zone.face", "\"xmin\" ... \"zmax\", or a list of them", "-",
     "a slab of the sample's bounding box; several: the union of their slabs, one rigid frame. Or `group`",
     KeyType::Text},
    {"loading.zone.group", "string", "-",
     "a mesh physical group: DEs within `thickness` of a surface group, or inside a volume group", KeyType::Text},
    {"loading.zone.thickness", "[m]", 0, {0, kInf, true}, "of a face's slab", KeyType::Number, "required for a face"},
    {"loading.zone.displacement", "[dx, dy, dz]", "[0, 0, 0]", "reached at the end of the ramp [m]; or `velocity`",
     KeyType::Vector},
    {"loading.zone.velocity", "[vx, vy, vz]", "-", "reached at the end of the ramp [m/s]; or `displacement`",
     KeyType::Vector},
    {"loading.zone.components", "letters among x, y, z", "\"xyz\"", "the imposed components; the others stay free",
     KeyType::Text},
    {"loading.zone.ramp", "[s]", 0, {0, kInf}, "smooth, from rest to rest (0: at once)"},
    {"loading.zone.start", "[s]", 0, {0, kInf}, "the ramp starts then"},
    {"loading.zone.within", "[[xmin, ymin, zmin], [xmax, ymax, zmax]]", "-",
     "keep only DEs whose centre is in this box [m]", KeyType::Box},
    {"loading.zone.force", "[fx, fy, fz]", "-",
     "force control [N]: these components move the zone as one rigid body, driven by force x s(t) plus the "
     "sample's reaction", KeyType::Vector},
    {"loading.zone.force_components", "letters among x, y, z", "the non-zero ones of `force`",
     "the components driven by the force", KeyType::Text},
    {"loading.zone.force_ramp", "[s]", -1, {0, kInf},
     "the force's own ramp, so that a frame can be pushed first and pulled later", KeyType::Number, "`ramp`"},
    {"loading.zone.force_start", "[s]", -1, {0, kInf}, "the force's own start", KeyType::Number, "`start`"},
    {"loading.zone.stroke", "[m]", 0, {0, kInf},
     "end stops: the force-driven travel stays within +- stroke (an actuator's stroke, a frame's stop); the zone "
     "stops dead there while the load pushes on. summary.json reports each zone's force_travel; 0: no stops"},
    {"loading.zone.force_until", "[s]", -1, {0, kInf},
     "a component both force-driven and listed in `components` is force-driven until then and imposed from then on, "
     "from where it is", KeyType::Number, "force-driven to the end"},
    {"loading.platen", "tables", "none", "rigid platens, for test = \"zones\"", KeyType::Tables},
    {"loading.platen.name", "string", "required", "its series.csv columns `<name>_fx`, `_fy`, `_fz` [N]",
     KeyType::Text},
    {"loading.platen.point", "[x, y, z]", "required", "a point of the plane [m]", KeyType::Vector},
    {"loading.platen.normal", "[nx, ny, nz]", "required", "towards the sample", KeyType::Vector},
    {"loading.platen.velocity", "[vx, vy, vz]", "[0, 0, 0]", "[m/s], reached after the ramp", KeyType::Vector},
    {"loading.platen.ramp", "[s]", 0, {0, kInf}, "smooth, from rest"},
    {"loading.platen.touch", "bool", "true", "slide the plane along its normal onto the outermost DE at the start",
     KeyType::Flag},
    {"loading.platen.friction_angle", "[deg]", 0, {0, 90, false, true}, "Coulomb angle against the DEs",
     KeyType::Number, "material.contact_friction_angle"},
};
}  // namespace

std::span<const ScenarioKey> loadingKeys() { return kKeys; }

void readLoading(const Input& in, Scenario& s) {
  Reader& r = in.r;
  [[maybe_unused]] const toml::table& root = in.root;
  [[maybe_unused]] const std::string& path = in.path;
  [[maybe_unused]] const auto& given = in.given;
  const MaterialSection& m = s.material;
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
  L.strain = r.number("loading.strain");
  L.duration = r.number("loading.duration");
  L.transits = r.number("loading.transits");
  L.hold = r.number("loading.hold");
  L.zoneThickness = r.number("loading.zone_thickness");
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
      Reader z(*el.as_table(), path, prefix, &given, "loading.zone.");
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
      spec.thickness = z.number("thickness");
      if (!z.has("thickness") && face) z.fail(&el, "thickness", "a face zone needs its thickness [m]");
      const bool disp = z.has("displacement"), vel = z.has("velocity");
      if (disp && vel) z.fail(&el, "velocity", "give displacement or velocity, not both");
      spec.velocityMode = vel;
      spec.displacement = vel ? z.vec3("velocity", Vec3::Zero()) : z.vec3("displacement", Vec3::Zero());
      const std::string comps = z.string("components", "xyz");
      if (comps.empty() || comps.find_first_not_of("xyz") != std::string::npos)
        z.fail(el.as_table()->get("components"), "components", "expected letters among x, y, z, like \"z\" or \"xyz\"");
      for (int a = 0; a < 3; ++a) spec.imposed[a] = comps.find(char('x' + a)) != std::string::npos;
      spec.duration = z.number("ramp");
      spec.start = z.number("start");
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
        spec.forceDuration = z.number("force_ramp");
        spec.forceStart = z.number("force_start");
        spec.stroke = z.number("stroke");
        // Force first, then imposed motion: Nooru-Mohamed's top frame is free
        // (zero normal force) while the shear rises, then pulled.
        spec.forceUntil = z.number("force_until");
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
      spec.within = z.box("within");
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
      Reader z(*el.as_table(), path, "loading.platen[" + std::to_string(++k) + "].", &given, "loading.platen.");
      Platen w;
      if (!z.has("name")) z.fail(&el, "name", "each platen needs a name");
      w.name = z.string("name", "");
      uniqueLoadName(z, el, w.name);
      if (!z.has("point") || !z.has("normal")) z.fail(&el, "point", "a platen needs a point and a normal (towards the sample)");
      w.point = z.vec3("point", Vec3::Zero());
      w.normal = z.vec3("normal", Vec3::UnitZ());
      if (!(w.normal.norm() > 0)) z.fail(el.as_table()->get("normal"), "normal", "expected a non-zero vector");
      w.velocity = z.vec3("velocity", Vec3::Zero());
      w.ramp = z.number("ramp");
      w.touch = z.boolean("touch", true);
      const double phi = z.numberOr("friction_angle", m.contactFrictionAngle ? *m.contactFrictionAngle / kDeg : 0.0);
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
}

}  // namespace demix::scenario_input
