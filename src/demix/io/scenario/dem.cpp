// [dem]
#include "demix/io/scenario/reader.hpp"

namespace demix::scenario_input {

namespace {
const ScenarioKey kKeys[] = {
    {"dem.time_step", "[s]", 0, {0, kInf},
     "0: `time_step_safety` x the critical step (docs/dem.md); a step above the smallest critical step (the DEM's or "
     "an FE part's) is refused"},
    {"dem.time_step_safety", "[-]", 0.5, {0, 1, true}, "of the critical step, when `time_step` is 0"},
    {"dem.time_step_bound", "\"gershgorin\", \"spectral\"", "\"gershgorin\"",
     "the DEs' critical step: from a bound per DE with every spring at its worst, or from the largest "
     "eigenfrequency of their springs' assembled stiffness, 1.65-2.2 times longer (docs/dem.md)",
     KeyType::Text},
    {"dem.rebalance_above", "[-]", 1.2, {1, kInf},
     "spread over processes (docs/parallel.md): the busiest process's work (links and acting contacts) over the "
     "mean past which the model is spread anew, at a contact list's build; inf: never"},
};
}  // namespace

std::span<const ScenarioKey> demKeys() { return kKeys; }

void readDem(const Input& in, Scenario& s) {
  Reader& r = in.r;
  [[maybe_unused]] const toml::table& root = in.root;
  [[maybe_unused]] const std::string& path = in.path;
  [[maybe_unused]] const auto& given = in.given;
  s.dem.timeStep = r.number("dem.time_step");
  s.dem.timeStepSafety = r.number("dem.time_step_safety");
  s.dem.spectralStep = r.string("dem.time_step_bound", "gershgorin", {"gershgorin", "spectral"}) == "spectral";
  s.dem.rebalanceAbove = r.number("dem.rebalance_above");
}

}  // namespace demix::scenario_input
