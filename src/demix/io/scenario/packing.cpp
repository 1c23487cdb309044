// [packing]
#include "demix/io/scenario/reader.hpp"

namespace demix::scenario_input {

namespace {
const ScenarioKey kKeys[] = {
    {"packing.rmin", "[m]", 0, {0, kInf, true}, "smallest sphere radius; with rmax (both or neither), rmin < rmax",
     KeyType::Number, "from the mesh"},
    {"packing.rmax", "[m]", 0, {0, kInf, true}, "largest sphere radius", KeyType::Number, "from the mesh"},
    {"packing.radius_ratio", "[-]", 3, {1, 100, true}, "rmax / rmin when derived from the mesh"},
    {"packing.edge_to_diameter", "[-]", 4, {0, 100, true}, "mean tet edge / mean sphere diameter when derived"},
    {"packing.overlap_tolerance", "[-]", 1e-4, {0, 0.1, true}, "allowed overlap / (R_I + R_J)"},
    {"packing.seed", "[-]", 1, {0, 9.2e18}, "random stream of the void filling", KeyType::Integer},
    {"packing.max_fill_passes", "[-]", 12, {1, 1000}, "void-filling passes at most", KeyType::Integer},
    {"packing.size_distribution", "\"greedy\", \"regular\"", "\"greedy\"",
     "greedy: each rule takes the largest radius it can (peaks at rmin and rmax); regular: no peak at rmax, more DEs "
     "(docs/packing.md)", KeyType::Text},
    {"packing.interaction_range", "[-]", 1.2, {1, 3},
     "cohesive links join pairs closer than this x (R_I + R_J) (metrics and DEM)"},
    {"packing.assembly", "path", "-",
     "use this assembly file (.dea, from `demix pack`) instead of meshing and padding; relative to the scenario's "
     "folder", KeyType::Text},
    {"packing.accept_thin_members", "string", "\"\"",
     "why members thinner than 19 Rmax are meant (docs/validation/resolution.md): the warning about them is then left "
     "out, and summary.json keeps the reason as `resolution_accepted`", KeyType::Text},
};
}  // namespace

std::span<const ScenarioKey> packingKeys() { return kKeys; }

void readPacking(const Input& in, Scenario& s) {
  Reader& r = in.r;
  [[maybe_unused]] const toml::table& root = in.root;
  [[maybe_unused]] const std::string& path = in.path;
  [[maybe_unused]] const auto& given = in.given;
  auto& p = s.packing;
  bool hasMin = r.has("packing.rmin"), hasMax = r.has("packing.rmax");
  if (hasMin != hasMax)
    r.fail(root.at_path(hasMin ? "packing.rmin" : "packing.rmax").node(), hasMin ? "packing.rmax" : "packing.rmin",
           "give both rmin and rmax, or neither (then they follow the mesh)");
  p.rmin = r.number("packing.rmin");
  p.rmax = r.number("packing.rmax");
  if (hasMin && p.rmin >= p.rmax)
    r.fail(root.at_path("packing.rmin").node(), "packing.rmin", "rmin must be smaller than rmax");
  p.radiusRatio = r.number("packing.radius_ratio");
  p.edgeToDiameter = r.number("packing.edge_to_diameter");
  p.overlapTolerance = r.number("packing.overlap_tolerance");
  p.seed = std::uint64_t(r.integer("packing.seed"));
  p.maxFillPasses = int(r.integer("packing.max_fill_passes"));
  p.regularSizes = r.string("packing.size_distribution", "greedy", {"greedy", "regular"}) == "regular";
  s.interactionRange = r.number("packing.interaction_range");
  if (r.has("packing.assembly")) s.assemblyFile = in.pathKey("packing.assembly");
  s.thinMembersAccepted = r.string("packing.accept_thin_members", "");
}

}  // namespace demix::scenario_input
