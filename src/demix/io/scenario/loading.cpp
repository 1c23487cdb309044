// [loading]
#include "demix/io/scenario/reader.hpp"

namespace demix::scenario_input {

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
}

}  // namespace demix::scenario_input
