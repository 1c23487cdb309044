#pragma once
// The calibration file `demix calibrate` writes (calibration.toml): what
// was identified, in [material], with one comment per value saying whether
// it replaces the scenario's; tables recording how (targets, measurements);
// and the [packing] it belongs to. readCalibration (io/scenario.hpp) reads it
// back. One writer, so every stage's file has the same shape.
#include <filesystem>
#include <string>
#include <variant>
#include <vector>

#include "demix/io/scenario.hpp"

namespace demix {

struct CalibrationFile {
  using Value = std::variant<double, long, std::string>;
  struct Entry {
    std::string key;
    Value value;
    std::string comment;  ///< after the value, on its line; may be empty
  };
  struct Table {
    std::string comment;  ///< lines above it (without "# "); may be empty
    std::string name;
    std::vector<Entry> entries;
  };
  std::string heading;           ///< the file's first comment lines (without "# ")
  std::vector<Entry> material;   ///< [material]: alpha, beta, gamma, then identified strengths
  std::vector<Table> tables;     ///< how they were identified
  CalibrationPacking packing;    ///< the [packing] they belong to
};

/// alpha, beta, gamma as the first [material] entries.
std::vector<CalibrationFile::Entry> elasticEntries(const MicroMacroParams& p);

/// Write it; FileError if the file cannot be written.
void writeCalibrationFile(const std::filesystem::path& file, const CalibrationFile& c);

}  // namespace demix
