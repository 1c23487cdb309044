#pragma once
// summary.json of demix run, piece by piece (docs/summary.md): the head
// (command, version, scenario, material as used), a lab test's and a zone
// run's results, what each FE part weighs and whether its bars broke, and
// where the loop's time went.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "demix/solver/lab_test.hpp"
#include "demix/solver/zone_run.hpp"

namespace demix {

/// The parameters the run used, after a calibration file replaced the scenario's.
nlohmann::json materialJson(const MicroMacroParams& m, const DemControls& c);
nlohmann::json toJson(const LabTestResult& r);
/// The core fragments' figures (the seed's are in the results).
nlohmann::json toJson(const FragmentTables& t);
/// Zones, platens, FE drives and the run's counts and energies.
nlohmann::json toJson(const ZoneRunResult& r);
/// Each FE part's mass and, for bars, its broken elements and largest
/// strains; `brokenBars` gets "name (n elements)" for each bar that broke.
nlohmann::json fePartsJson(const FeModel& fe, std::vector<std::string>& brokenBars);
/// Per step, each part of the step (Model::stepProfile) and the rest of the
/// loop (samples, frames, checkpoints, progress), and the link updates per
/// second, and the process's peak memory; `line` gets the same in one line
/// for the user.
nlohmann::json stepTiming(const Model& m, double loopSeconds, std::size_t links, std::string& line);

}  // namespace demix
