#pragma once
// demix calibrate's work, in the library: the stage the scenario asks for,
// its tests, calibration.toml, calibration.csv and summary.json in a result
// folder (docs/calibration.md). On a lab-test scenario: alpha, beta, gamma
// for E and nu, then xi for a fracture energy and C0 for a compressive
// strength when asked; on a zones scenario: xi on a notched sample, T in
// the Brazilian test, or lambda_a on a pull-out.
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "demix/io/scenario.hpp"
#include "demix/solver/time_loop.hpp"

namespace demix {

struct CalibrationOptions {
  std::filesystem::path output;  ///< the result folder; empty: the scenario's output.directory
  double maxMemoryGiB = 8;       ///< the size guard's limit on meshing and padding
  /// Lines for the user (each test, the result); may be empty.
  std::function<void(const std::string&)> note;
};

/// A calibration stage's controls, as demix calibrate sets them: the
/// scenario's, without frames; `elastic`: without fracture too (the
/// elastic stage stays elastic).
DemControls stageControls(const Scenario& s, bool elastic);

/// The scenario's calibration, written; returns its summary.json. Throws
/// InputError, writing nothing, when the targets are not reached.
nlohmann::json runCalibration(const Scenario& s, const CalibrationOptions& options);

}  // namespace demix
