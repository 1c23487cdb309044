#pragma once
// Imposed motion on named zones of discrete elements: a slab along a face
// of the sample, or a mesh physical group. Components not imposed stay free.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "demix/core/vec3.hpp"
#include "demix/dem/particles.hpp"
#include "demix/mesh/tet_mesh.hpp"

namespace demix {

struct ZoneSpec {
  std::string name;
  std::string face;              ///< "xmin" ... "zmax": a slab of the sample's bounding box
  std::string group;             ///< or a mesh physical group (surface: within thickness of it; volume: inside)
  double thickness = 0;          ///< slab / surface layer thickness [m]
  Vec3 displacement{Vec3::Zero()};  ///< displacement reached at the end of the ramp [m]
  std::optional<Vec3> velocity;  ///< or a velocity reached at the end of the ramp [m/s]
  std::array<bool, 3> imposed{true, true, true};  ///< which components are imposed
  double duration = 0;           ///< ramp duration [s]
  std::string source;            ///< where it was defined, for messages
};

/// A zone ready for the time loop.
struct Zone {
  std::string name;
  std::vector<int> members;             ///< particle indices, increasing
  std::array<bool, 3> imposed{true, true, true};
  Vec3 displacement{Vec3::Zero()};
  std::optional<Vec3> velocity;
  double duration = 0;
  Vec3 reaction{Vec3::Zero()};          ///< force the zone applies to the rest of the sample [N]
  double area = 0;                      ///< loaded section, for stresses [m^2]

  /// Imposed displacement at time t. Displacement mode: smooth ramp
  /// u s(t/T), s(x) = x - sin(2 pi x) / (2 pi), at rest at both ends.
  /// Velocity mode: v (1 - cos(pi t/T)) / 2 then v, integrated.
  Vec3 displacementAt(double t) const;
};

/// Select the DEs of a zone. Throws InputError naming the zone if it selects none.
Zone makeZone(const ZoneSpec& spec, const Particles& p, const TetMesh* mesh);

}  // namespace demix
