#pragma once
// A result folder, written safely (docs/reliability.md):
//  - results go into a staging folder beside the target, "<dir>.demix-staging-<run id>",
//    held under flock for the whole run: a second run on the same target is
//    refused at once, and staging folders of runs that died are found (their
//    lock is free) and removed;
//  - a result carries demix's marker ".demix-result" (format version, run id,
//    the files it wrote); only a folder with that marker, or an empty one,
//    may be replaced, and only when it holds nothing demix did not write;
//  - commit() moves the earlier result aside, moves the new one into place,
//    then deletes the earlier one's own files: at no moment is neither there;
//  - without commit(), the staging folder is removed.
#include <filesystem>
#include <string>
#include <vector>

namespace demix {

/// The marker file's name inside a result folder.
inline constexpr const char* kResultMarker = ".demix-result";

class OutputDir {
 public:
  /// `dir` as the user gave it (relative to the working directory);
  /// `command` is recorded in the marker; `scenario` (may be empty) is the
  /// input file, whose own folder may not be the output. Throws InputError
  /// for a target that is not safe to write.
  OutputDir(const std::filesystem::path& dir, const std::string& command, const std::filesystem::path& scenario = {});
  /// Go on writing the staging folder of an earlier run that stopped
  /// (a restart from its checkpoint): `staging` must be that folder, its
  /// marker must carry `runId`, and no live run may hold it. Without
  /// commit() the folder stays as it is, with its checkpoint.
  static OutputDir resume(const std::filesystem::path& staging, const std::string& runId);
  ~OutputDir();
  OutputDir(OutputDir&&) noexcept;
  OutputDir(const OutputDir&) = delete;
  OutputDir& operator=(const OutputDir&) = delete;

  /// Path of a file inside the staging folder.
  std::filesystem::path file(const std::string& name) const { return staging_ / name; }
  /// Replace the target by the staging folder (see above).
  void commit();
  /// Leave the staging folder as it is, unlocked, for a later restart
  /// (a run interrupted after writing its checkpoint).
  void keepForRestart() { kept_ = true; }
  const std::filesystem::path& stagingPath() const { return staging_; }
  const std::filesystem::path& finalPath() const { return final_; }
  const std::string& runId() const { return runId_; }

  /// The target as demix will use it: absolute, normal, no trailing '/'.
  /// Throws InputError for the root, the working directory or a folder
  /// above it, and the scenario's folder or one above it.
  static std::filesystem::path normalise(const std::filesystem::path& dir, const std::filesystem::path& scenario);

 private:
  OutputDir() = default;
  void removeStaleSiblings();
  std::filesystem::path final_, staging_;
  std::string command_, runId_;
  int lockFd_ = -1;
  bool committed_ = false, kept_ = false;
};

/// The entries a result folder's marker lists, if `dir` holds a valid
/// marker; nullopt-like empty + false otherwise.
bool readResultMarker(const std::filesystem::path& dir, std::vector<std::string>& files);
/// The run id in `dir`'s marker, or "" if it has none.
std::string resultRunId(const std::filesystem::path& dir);

}  // namespace demix
