#include "demix/io/output_dir.hpp"

#include "demix/core/error.hpp"

namespace demix {

namespace fs = std::filesystem;

namespace {
bool replaceable(const fs::path& dir) {
  std::error_code ec;
  if (!fs::exists(dir, ec)) return true;
  if (!fs::is_directory(dir, ec)) return false;
  return fs::is_empty(dir, ec) || fs::exists(dir / "summary.json", ec);
}
}  // namespace

OutputDir::OutputDir(fs::path dir) : final_(std::move(dir)) {
  if (final_.empty()) throw InputError("output directory name is empty");
  if (!replaceable(final_))
    throw InputError(final_.string() + ": exists and is not a demix result folder; choose another output directory");
  staging_ = final_;
  staging_ += ".partial";
  std::error_code ec;
  fs::remove_all(staging_, ec);
  fs::create_directories(staging_, ec);
  if (ec) throw InputError(staging_.string() + ": cannot create output directory (" + ec.message() + ")");
}

OutputDir::~OutputDir() {
  if (committed_) return;
  std::error_code ec;
  fs::remove_all(staging_, ec);
}

void OutputDir::commit() {
  std::error_code ec;
  fs::remove_all(final_, ec);
  fs::rename(staging_, final_, ec);
  if (ec) throw InputError(final_.string() + ": cannot move results into place (" + ec.message() + ")");
  committed_ = true;
}

}  // namespace demix
