// [output]
#include "demix/io/scenario/reader.hpp"

namespace demix::scenario_input {

void readOutput(const Input& in, Scenario& s) {
  Reader& r = in.r;
  [[maybe_unused]] const toml::table& root = in.root;
  [[maybe_unused]] const std::string& path = in.path;
  [[maybe_unused]] const auto& given = in.given;
  s.output.directory = in.pathKey("output.directory", s.output.directory);
  s.output.vtk = r.boolean("output.vtk", true);
  s.output.plots = r.boolean("output.plots", true);
  s.output.frames = int(r.integer("output.frames", 10, 0, 100000));
  s.output.samples = int(r.integer("output.samples", 200, 1, 10000000));
}

}  // namespace demix::scenario_input
