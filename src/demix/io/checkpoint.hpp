#pragma once
// Checkpoints: the complete state of a run in one HDF5 file, written to a
// temporary file and renamed over the previous one only once complete.
// Layout: root attributes `format` = "demix-checkpoint", `version`,
// `demix_version`, `run_id`; datasets `scenario_text`, `overrides` (the
// --set list, one per line); then one group per store as Model::archive
// and the run's own counters list them (docs/file-formats.md).
#include <filesystem>
#include <functional>
#include <string>

#include "demix/core/state_archive.hpp"

namespace demix {

inline constexpr const char* kCheckpointFormat = "demix-checkpoint";
inline constexpr int kCheckpointVersion = 7;  // 2: rolling resistance's moments; 3: FE-FE contact; 4: settle window; 5: bars' face strain; 6: rolling dashpot; 7: checksums, platens' friction work

struct CheckpointInfo {
  std::string demixVersion;
  std::string runId;         ///< of the run that wrote it (its staging folder)
  std::string scenarioText;  ///< the scenario file as it was read
  std::string overrides;     ///< --set KEY=VALUE, one per line
  long step = 0;
  double time = 0;           ///< [s]
};

/// Write `info` and what `body` archives to `file`, through `file`.tmp.
/// Throws FileError naming the file if HDF5 cannot write it.
void writeCheckpoint(const std::filesystem::path& file, const CheckpointInfo& info,
                     const std::function<void(StateArchive&)>& body);
/// The header of a checkpoint. Throws InputError naming the file if it is
/// not one (truncated, another HDF5 file, another format version).
CheckpointInfo readCheckpointInfo(const std::filesystem::path& file);
/// Restore what `body` archives from `file`; InputError for a missing or
/// mis-shaped dataset, naming it.
void readCheckpoint(const std::filesystem::path& file, const std::function<void(StateArchive&)>& body);

/// The first datasets that differ between two checkpoints, bit for bit
/// ("/model/particles/position: 3071 of 9231 values differ"), or "" if
/// every dataset under `group` is the same in both.
std::string checkpointDifference(const std::filesystem::path& a, const std::filesystem::path& b,
                                 const std::string& group = "/model", std::size_t maxLines = 10);

/// What differs between two scenario texts, line by line, for a refused
/// restart ("line 12: saved `a = 1`, now `a = 2`"); empty if they agree.
std::string scenarioDifference(const std::string& saved, const std::string& now, std::size_t maxLines = 5);

}  // namespace demix
