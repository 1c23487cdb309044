// [dem]
#include "demix/io/scenario/reader.hpp"

namespace demix::scenario_input {

void readDem(const Input& in, Scenario& s) {
  Reader& r = in.r;
  [[maybe_unused]] const toml::table& root = in.root;
  [[maybe_unused]] const std::string& path = in.path;
  [[maybe_unused]] const auto& given = in.given;
  s.dem.timeStep = r.number("dem.time_step", 0, 0, kInf);
  s.dem.timeStepSafety = r.number("dem.time_step_safety", 0.5, 0, 1, true);
}

}  // namespace demix::scenario_input
