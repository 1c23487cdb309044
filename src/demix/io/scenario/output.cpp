// [output]
#include "demix/io/scenario/reader.hpp"

namespace demix::scenario_input {

namespace {
const ScenarioKey kKeys[] = {
    {"output.directory", "path", "\"demix-out\"",
     "results folder, relative to the scenario's folder (`-o`, relative to the working directory, overrides). An "
     "existing folder is replaced only if it is empty or an earlier demix result (its `.demix-result` marker) holding "
     "nothing demix did not write; see docs/reliability.md", KeyType::Text},
    {"output.vtk", "bool", "true", "spheres.vtu, mesh.vtu", KeyType::Flag},
    {"output.plots", "bool", "true",
     "pack: radius_histogram.png, rosettes.png; run: curves.png (Debian's python3-matplotlib; `DEMIX_PYTHON` picks "
     "another interpreter)", KeyType::Flag},
    {"output.frames", "[-]", 10, {0, 100000}, "run: ParaView frames (dem.pvd + frames/*.vtu)", KeyType::Integer},
    {"output.samples", "[-]", 200, {1, 10000000}, "run: rows of series.csv", KeyType::Integer},
    {"output.probe", "tables", "none",
     "zone runs: DEs whose mean displacement series.csv follows (`<name>_ux`, `_uy`, `_uz`), and summary.json's "
     "`result.probes[]`", KeyType::Tables},
    {"output.probe.name", "string", "required", "the columns' prefix: not a zone's, a drive's or another probe's",
     KeyType::Text},
    {"output.probe.within", "[[xmin, ymin, zmin], [xmax, ymax, zmax]]", "required",
     "the DEs whose initial centre lies in this box [m]; a box without one is an error", KeyType::Box},
};
}  // namespace

std::span<const ScenarioKey> outputKeys() { return kKeys; }

void readOutput(const Input& in, Scenario& s) {
  Reader& r = in.r;
  [[maybe_unused]] const toml::table& root = in.root;
  [[maybe_unused]] const std::string& path = in.path;
  [[maybe_unused]] const auto& given = in.given;
  s.output.directory = in.pathKey("output.directory", s.output.directory);
  s.output.vtk = r.boolean("output.vtk", true);
  s.output.plots = r.boolean("output.plots", true);
  s.output.frames = int(r.integer("output.frames"));
  s.output.samples = int(r.integer("output.samples"));
  r.forEachTable("output.probe", [&](Reader& z, const toml::node& el) {
    DeProbeSpec p;
    if (!z.has("name")) z.fail(&el, "name", "each probe needs a name");
    p.name = z.string("name", "");
    const bool taken = isNamed(s.output.probes, p.name) || isNamed(s.fem.probes, p.name) ||
                       isNamed(s.loading.zones, p.name) || isNamed(s.fem.drives, p.name);
    if (taken) z.fail(el.as_table()->get("name"), "name", "the name '" + p.name + "' is used twice in series.csv's columns");
    if (!z.has("within")) z.fail(&el, "within", "give the box of the probe's DEs [[xmin, ymin, zmin], [xmax, ymax, zmax]] [m]");
    p.within = *z.box("within");
    if (s.loading.test != LoadingTest::Zones)
      z.fail(&el, "name", "probes are for zone runs (loading.test = \"zones\"); a lab test reports its own strains");
    s.output.probes.push_back(p);
  });
}

}  // namespace demix::scenario_input
