#pragma once
// Imposed motion on named zones of discrete elements: a slab along a face
// of the sample, or a mesh physical group. Components not imposed stay free.
#include <array>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "demix/core/vec3.hpp"
#include "demix/dem/particles.hpp"
#include "demix/mesh/tet_mesh.hpp"

namespace demix {

struct ZoneSpec {
  std::string name;
  std::string face;              ///< "xmin" ... "zmax": a slab of the sample's bounding box; or several
                                 ///< joined by '+' ("ymax+xmin"): the union of their slabs, one rigid frame
  std::string group;             ///< or a mesh physical group (surface: within thickness of it; volume: inside)
  double thickness = 0;          ///< slab / surface layer thickness [m]
  Vec3 displacement{Vec3::Zero()};  ///< uniform part of the motion [m] (velocity mode: [m/s])
  Eigen::Matrix3d gradient{Eigen::Matrix3d::Zero()};  ///< affine part: + gradient (x0 - centre) [-] ([1/s])
  Vec3 centre{Vec3::Zero()};        ///< [m]
  bool velocityMode = false;        ///< the motion is a velocity reached at the end of the ramp
  std::array<bool, 3> imposed{true, true, true};  ///< which components are imposed
  double duration = 0;           ///< ramp duration [s]
  double start = 0;              ///< the motion starts at this time [s]
  std::optional<Box3> within;    ///< keep only DEs whose centre lies in this box
  /// Force control: these components move the zone as one rigid body
  /// driven by `force` s(t) (the ramp of displacement mode, held after it)
  /// plus the sample's reaction; a component also imposed is imposed only
  /// from forceUntil on.
  std::array<bool, 3> forceControlled{false, false, false};
  Vec3 force{Vec3::Zero()};         ///< [N]
  double forceDuration = -1, forceStart = -1;  ///< the force's own ramp [s]; < 0: the zone's
  double stroke = 0;             ///< end stops at +- stroke of travel for force-driven components [m]; 0: none
  double forceUntil = -1;        ///< from this time on [s], components both force-driven and imposed follow
                                 ///< the imposed motion, from where they are; < 0: never
  std::string source;            ///< where it was defined, for messages
};

/// A zone ready for the time loop. Particle i of the zone follows
/// motionOf(x0_i) profile(t): a uniform and an affine part (for a pure
/// shear imposed on all faces, say), times a smooth ramp.
struct Zone {
  std::string name;
  std::vector<int> members;             ///< particle indices, increasing
  std::array<bool, 3> imposed{true, true, true};
  Vec3 displacement{Vec3::Zero()};
  Eigen::Matrix3d gradient{Eigen::Matrix3d::Zero()};
  Vec3 centre{Vec3::Zero()};
  bool velocityMode = false;
  double duration = 0;
  double start = 0;
  std::array<bool, 3> forceControlled{false, false, false};
  Vec3 force{Vec3::Zero()};
  double forceDuration = 0, forceStart = 0;
  double stroke = 0;                    ///< end stops of the force-driven travel [m]; 0: none
  double forceUntil = std::numeric_limits<double>::infinity();  ///< force control of imposed components ends then [s]
  std::array<bool, 3> driven{false, false, false};  ///< force-driven in the current step
  double mass = 0;                      ///< of its DEs, for force control [kg]
  Vec3 rigidVelocity{Vec3::Zero()};     ///< force-controlled components, at t - dt/2 [m/s]
  Vec3 travel{Vec3::Zero()};            ///< force-controlled components, from the start [m]
  Vec3 reaction{Vec3::Zero()};          ///< force the zone applies to the rest of the sample [N]
  double peakReaction = 0;              ///< largest |reaction| so far [N]
  double area = 0;                      ///< loaded section, for stresses [m^2]

  Vec3 motionOf(const Vec3& x0) const { return displacement + gradient * (x0 - centre); }
  /// Displacement mode: s(t/T) with s(x) = x - sin(2 pi x) / (2 pi), from
  /// rest to rest, 1 after T. Velocity mode: the integral of the ramp
  /// (1 - cos(pi t/T)) / 2, then t - T/2 [s].
  double profile(double t) const;
  /// s(t) of displacement mode, for the force of force-controlled components.
  double forceProfile(double t) const;
};

/// Select the DEs of a zone. Throws InputError naming the zone if it selects none.
Zone makeZone(const ZoneSpec& spec, const Particles& p, const TetMesh* mesh);

}  // namespace demix
