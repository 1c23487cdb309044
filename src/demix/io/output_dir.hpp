#pragma once
// Results are written into "<dir>.partial" and moved to "<dir>" only when
// complete, so an interrupted or failed command leaves nothing that looks
// like a result.
#include <filesystem>

namespace demix {

class OutputDir {
 public:
  /// Throws InputError if `dir` exists and is not an earlier demix result
  /// (a folder holding summary.json) or an empty folder.
  explicit OutputDir(std::filesystem::path dir);
  ~OutputDir();  ///< removes the staging folder unless committed
  OutputDir(const OutputDir&) = delete;
  OutputDir& operator=(const OutputDir&) = delete;

  /// Path of a file inside the staging folder.
  std::filesystem::path file(const std::string& name) const { return staging_ / name; }
  /// Replace `dir` by the staging folder.
  void commit();
  const std::filesystem::path& finalPath() const { return final_; }

 private:
  std::filesystem::path final_, staging_;
  bool committed_ = false;
};

}  // namespace demix
