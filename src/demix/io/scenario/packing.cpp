// [packing]
#include "demix/io/scenario/reader.hpp"

namespace demix::scenario_input {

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
  p.rmin = r.number("packing.rmin", 0, 0, kInf, true);
  p.rmax = r.number("packing.rmax", 0, 0, kInf, true);
  if (hasMin && p.rmin >= p.rmax)
    r.fail(root.at_path("packing.rmin").node(), "packing.rmin", "rmin must be smaller than rmax");
  p.radiusRatio = r.number("packing.radius_ratio", 3.0, 1, 100, true);
  p.edgeToDiameter = r.number("packing.edge_to_diameter", 4.0, 0, 100, true);
  p.overlapTolerance = r.number("packing.overlap_tolerance", 1e-4, 0, 0.1, true);
  p.seed = std::uint64_t(r.integer("packing.seed", 1, 0, std::numeric_limits<std::int64_t>::max()));
  p.maxFillPasses = int(r.integer("packing.max_fill_passes", 12, 1, 1000));
  p.regularSizes = r.string("packing.size_distribution", "greedy", {"greedy", "regular"}) == "regular";
  s.interactionRange = r.number("packing.interaction_range", 1.2, 1.0, 3.0);
  if (r.has("packing.assembly")) s.assemblyFile = in.pathKey("packing.assembly");
  s.thinMembersAccepted = r.string("packing.accept_thin_members", "");
}

}  // namespace demix::scenario_input
