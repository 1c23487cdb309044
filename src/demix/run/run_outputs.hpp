#pragma once
// The files a run writes as it goes, in its result folder: series.csv, the
// ParaView series (when asked), bar_profile.csv (with bond links), and the
// fragment tables at the end. Rows are given to it ready-made: what they
// hold is the run's business (run/run.cpp).
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "demix/core/state_archive.hpp"
#include "demix/io/output_dir.hpp"

namespace demix {

class Model;
class PvdSeries;
class BondReport;
struct FragmentTables;

class RunOutputs {
 public:
  /// `append`: go on with the files of a run that stopped (a restart),
  /// which archive() then cuts back to the checkpoint's lengths.
  RunOutputs(OutputDir dir, bool vtkFrames, bool barProfile, bool append);
  ~RunOutputs();
  RunOutputs(const RunOutputs&) = delete;
  RunOutputs& operator=(const RunOutputs&) = delete;

  /// A row (or the header); a row that cannot be written stops the run (FileError).
  void series(const std::string& text);
  void frame(const Model& m, int frame);
  /// bar_profile.csv at the model's time, once per time; the header while
  /// the file is empty (a restart may have cut it back to nothing).
  void profile(const Model& m, BondReport& bond);
  /// fragments.csv and core_fragments.csv.
  void writeFragmentTables(const FragmentTables& t);
  /// What a checkpoint keeps: the lengths of series.csv and bar_profile.csv,
  /// and the frames. Loading cuts the files back to those lengths.
  void archive(StateArchive& a);
  /// Close the files (the folder stays staged until dir().commit()).
  void close();
  /// The files written, for summary.json.
  nlohmann::json files() const;
  bool checkpoints = false;  ///< the run saves checkpoint.h5 here
  OutputDir& dir() { return dir_; }
  const OutputDir& dir() const { return dir_; }

 private:
  OutputDir dir_;
  std::ofstream csv_, profile_;
  bool partition_ = false;  // partition.vtu written (spread over processes)
  bool barProfile_, tables_ = false;
  double profileTime_ = -1;
  std::unique_ptr<PvdSeries> frames_;
};

}  // namespace demix
