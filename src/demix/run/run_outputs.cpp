#include "demix/run/run_outputs.hpp"

#include <filesystem>

#include "demix/analysis/fragments.hpp"
#include "demix/core/error.hpp"
#include "demix/core/file_write.hpp"
#include "demix/io/summary.hpp"
#include "demix/io/vtk_series.hpp"
#include "demix/model/model.hpp"
#include "demix/parallel/decomposition.hpp"
#include "demix/solver/bond_report.hpp"

namespace demix {

namespace fs = std::filesystem;

namespace {
void open(std::ofstream& f, const fs::path& path, bool append) {
  f.open(path, append ? std::ios::app : std::ios::trunc);
  checkWritten(f, path);
}

// A file the run appends to: its length at a checkpoint, and cut back to
// it on loading (rows written after the checkpoint, by a run that went
// on and died).
void keepLength(StateArchive& a, const char* key, std::ofstream& f, const fs::path& file) {
  f.flush();
  long bytes = a.loading() ? 0 : long(fs::file_size(file));
  a.value(key, bytes);
  if (!a.loading()) return;
  std::error_code ec;
  fs::resize_file(file, std::uintmax_t(bytes), ec);
  if (ec) throw InputError(file.string() + ": cannot go on with it (" + ec.message() + ")");
}
}  // namespace

RunOutputs::RunOutputs(OutputDir dir, bool vtkFrames, bool barProfile, bool append)
    : dir_(std::move(dir)), barProfile_(barProfile) {
  open(csv_, dir_.file("series.csv"), append);
  if (barProfile_) open(profile_, dir_.file("bar_profile.csv"), append);
  if (vtkFrames) frames_ = std::make_unique<PvdSeries>(dir_.file(""), "dem");
}

RunOutputs::~RunOutputs() = default;

void RunOutputs::series(const std::string& text) {
  csv_ << text;
  checkWritten(csv_, dir_.file("series.csv"));
}

void RunOutputs::frame(const Model& m, int frame) {
  if (!frames_) return;
  frames_->writeFrame(m.time(), frame, m.particles(), m.links(), m.fem(), m.bond());
  if (const Decomposition* d = m.decomposition(); d && !partition_) {
    writePartitionVtu(m.particles(), d->owner, dir_.file("partition.vtu").string());
    partition_ = true;
  }
}

void RunOutputs::profile(const Model& m, BondReport& bond) {
  if (!barProfile_ || m.time() == profileTime_) return;
  profile_.flush();
  bond.writeProfile(m, profile_, fs::file_size(dir_.file("bar_profile.csv")) == 0);
  profileTime_ = m.time();
}

void RunOutputs::writeFragmentTables(const FragmentTables& t) {
  writeFragmentsCsv(t.seed, dir_.file("fragments.csv").string());
  writeFragmentsCsv(t.core, dir_.file("core_fragments.csv").string());
  tables_ = true;
}

void RunOutputs::archive(StateArchive& a) {
  keepLength(a, "series_bytes", csv_, dir_.file("series.csv"));
  if (frames_) frames_->archive(a);
  if (barProfile_) keepLength(a, "bar_profile_bytes", profile_, dir_.file("bar_profile.csv"));
}

void RunOutputs::close() {
  csv_.close();
  checkWritten(csv_, dir_.file("series.csv"));
  if (barProfile_) {
    profile_.close();
    checkWritten(profile_, dir_.file("bar_profile.csv"));
  }
}

nlohmann::json RunOutputs::files() const {
  nlohmann::json f = {"series.csv"};
  if (tables_) f.push_back("fragments.csv"), f.push_back("core_fragments.csv");
  if (barProfile_) f.push_back("bar_profile.csv");
  if (frames_)
    for (const auto& name : frames_->files()) f.push_back(name);
  if (partition_) f.push_back("partition.vtu");
  if (checkpoints) f.push_back("checkpoint.h5");
  return f;
}

}  // namespace demix
