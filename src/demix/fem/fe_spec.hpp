#pragma once
// The FE parts of a scenario as plain data ([fem] in docs/scenario.md);
// coupling/fe_setup.hpp builds the FeModel from it next to the DEs.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "demix/fem/material.hpp"
#include "demix/mesh/gmsh_mesher.hpp"

namespace demix {

struct FeBarSpec {
  std::string name, material;
  std::vector<Vec3> points;  ///< polyline [m]
  double diameter = 0;       ///< [m]
  double elementSize = 0;    ///< [m]
  int rings = 4, sectors = 8;  ///< fibres of the section
};

struct FeSolidSpec {
  std::string name, material;
  bool rigid = false;
  ShapeSpec shape;                ///< box or cylinder, placed at `origin`
  Vec3 origin{Vec3::Zero()};      ///< [m]: the box's lowest corner, the cylinder's base centre
  std::string meshFile;           ///< instead of a shape (used as it is, in place)
  double elementSize = 0;         ///< [m]
  Vec3 rotation{Vec3::Zero()};    ///< of the built-in shape about x, then y, then z, before `origin` [rad]
  Vec3 velocity{Vec3::Zero()};    ///< initial [m/s]
  std::optional<Vec3> touch;      ///< slide along this direction until the part touches the DEs
};

struct FeDriveSpec {
  std::string name, part;
  std::string nodes = "all";     ///< "all", a surface group of the part, or a bar's "first" / "last" / "ends"
  Vec3 velocity{Vec3::Zero()};   ///< [m/s] after the ramp (zero: held fixed); or the displacement [m]
  bool displacementMode = false; ///< `displacement` given: reached from rest to rest over the ramp
  double ramp = 0;               ///< [s]
  std::array<bool, 3> axes{true, true, true};
  bool fixRotation = false;
};

/// A bar end welded to another part (docs/fem.md: clamped on a rigid body,
/// pinned on a solid).
struct FeTieSpec {
  std::string bar, end = "ends", part;
  double tolerance = 0;  ///< [m]; 0: half the bar's element size
};

/// A time series of a node set's mean displacement, and for a bar the
/// forces of its element nearest to `at`.
struct FeProbeSpec {
  std::string name, part, nodes = "all";
  std::optional<Vec3> at;
};

/// [fem.bond] or [[fem.bond]]: steel-concrete bond links on the bars
/// (coupling/bond_links.hpp), one law per table.
struct FeBondSpec {
  std::vector<std::string> bars;   ///< the bars it applies to; empty: those no other law names
  double interactionFactor = 1.5;  ///< lambda_a [-]
  /// The bond-slip envelope: fib MC2010 from fck (> 0), or given point by point.
  double fck = 0;                  ///< [Pa]
  bool smooth = false;             ///< a plain bar (its own MC2010 curve), not a ribbed one
  bool confined = true, goodBond = true;
  double clearRibSpacing = 0;      ///< s3 of the confined curve [m]
  double tauMax = 0, s1 = 0, s2 = 0, s3 = 0, alpha = 0.4, tauF = 0;  ///< [Pa], [m], [-], [Pa]
  double slipStiffness = 0;        ///< [Pa/m]
  double normalStiffness = 0;      ///< [Pa/m]
  double tensileStrength = 0, compressiveStrength = 0;  ///< of the normal spring [Pa]
  std::optional<Box3> within;      ///< only DEs whose centre lies in this box (the bonded length) [m]
  std::string calibration;         ///< the pull-out calibration file lambda_a and K_s came from, if any
  double calibratedDiameter = 0;   ///< the bar diameter they were identified for [m]
};

struct FemSection {
  std::vector<FeMaterial> materials;
  std::vector<FeBarSpec> bars;
  std::vector<FeSolidSpec> solids;
  std::vector<FeDriveSpec> drives;
  std::vector<FeTieSpec> ties;
  std::vector<FeProbeSpec> probes;
  std::vector<FeBondSpec> bonds;
  double damping = 0;                         ///< mass-proportional on FE nodes [1/s]
  std::optional<double> contactFrictionAngle;  ///< DE-FE [rad]; default: material.contact_friction_angle
  bool empty() const { return bars.empty() && solids.empty(); }
  /// Whether the part called `name` is a rigid body.
  bool isRigid(const std::string& name) const {
    for (const auto& sd : solids)
      if (sd.name == name) return sd.rigid;
    return false;
  }
  /// The bond law (index into `bonds`) of the bar called `bar`: the one that
  /// names it, else the one that names no bar; -1 if none bonds it.
  int bondLawOf(const std::string& bar) const {
    int fallback = -1;
    for (std::size_t l = 0; l < bonds.size(); ++l) {
      for (const auto& name : bonds[l].bars)
        if (name == bar) return int(l);
      if (bonds[l].bars.empty()) fallback = int(l);
    }
    return fallback;
  }
};

}  // namespace demix
