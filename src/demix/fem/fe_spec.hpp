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
  Vec3 velocity{Vec3::Zero()};    ///< initial [m/s]
  std::optional<Vec3> touch;      ///< slide along this direction until the part touches the DEs
};

struct FeDriveSpec {
  std::string name, part;
  std::string nodes = "all";     ///< "all", a surface group of the part, or a bar's "first" / "last" / "ends"
  Vec3 velocity{Vec3::Zero()};   ///< [m/s] after the ramp (zero: held fixed)
  double ramp = 0;               ///< [s]
  std::array<bool, 3> axes{true, true, true};
  bool fixRotation = false;
};

struct FemSection {
  std::vector<FeMaterial> materials;
  std::vector<FeBarSpec> bars;
  std::vector<FeSolidSpec> solids;
  std::vector<FeDriveSpec> drives;
  double damping = 0;                         ///< mass-proportional on FE nodes [1/s]
  std::optional<double> contactFrictionAngle;  ///< DE-FE [rad]; default: material.contact_friction_angle
  bool empty() const { return bars.empty() && solids.empty(); }
};

}  // namespace demix
