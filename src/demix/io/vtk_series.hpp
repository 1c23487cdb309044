#pragma once
// A ParaView time series: one .pvd file indexing frames of .vtu files,
// spheres (displacement, velocity, force) and links (line cells with their
// normal and tangential forces), so that one file opens the whole run.
#include <filesystem>
#include <string>
#include <vector>

#include "demix/core/state_archive.hpp"
#include "demix/dem/cohesive_links.hpp"
#include "demix/dem/particles.hpp"

namespace demix {

class FeModel;
struct BondLinks;

class PvdSeries {
 public:
  /// Frames go to `dir`/frames/, the index to `dir`/`name`.pvd.
  PvdSeries(std::filesystem::path dir, std::string name);
  /// Write the spheres and links (and the FE model and its bond links, if
  /// any) at `time` as frame number `frame`.
  void writeFrame(double time, int frame, const Particles& p, const CohesiveLinks& l, const FeModel* fe = nullptr,
                  const BondLinks* bond = nullptr);
  /// Rewrite the index (after every frame, so it is valid if a run stops).
  void writeIndex() const;
  std::vector<std::string> files() const;
  /// The frames written so far, for checkpoints. Loading also deletes the
  /// frame files written after the checkpoint (by a run that went on and
  /// died) and rewrites the index.
  void archive(StateArchive& a);

 private:
  std::vector<int> partsWritten() const;  ///< the Entry::part values present, increasing
  std::filesystem::path dir_;
  std::string name_;
  struct Entry {
    double time;
    int part;
    std::string file;
  };
  std::vector<Entry> entries_;
};

/// Spheres with displacement, velocity, force, radius, id; with `links`
/// under fracture also damage (share of broken links) and fragment id.
void writeParticlesVtu(const Particles& p, const std::string& path, const CohesiveLinks* links = nullptr);
void writeLinksVtu(const Particles& p, const CohesiveLinks& l, const std::string& path);
/// A run spread over processes: the DEs at their initial positions, with
/// radius and `rank`, the process that owns each (the partition, fixed).
void writePartitionVtu(const Particles& p, const std::vector<int>& owner, const std::string& path);
/// The FE model: bars as lines, solids as tets, rigid bodies as their
/// surface triangles. Points: displacement, velocity, radius (bars: for
/// ParaView's Tube filter). Cells: part id (field data part_names names
/// them), axial force and stress, torsion and the larger end bending moment
/// (bars), von Mises stress (solids), equivalent plastic strain, broken (bars).
void writeFeVtu(const FeModel& fe, const std::string& path);
/// Bond links as lines from the DE centre to P_N on the bar. Cells: bar
/// (part id), opening h - h0, slip u_S, normal force (tension > 0),
/// tangential force along the bar, bond stress, largest slip so far, and
/// whether the normal spring broke.
void writeBondVtu(const Particles& p, const FeModel& fe, const BondLinks& b, const std::string& path);

}  // namespace demix
