#pragma once
// FE nodes as struct of arrays: translations for every node, a rotation and
// rotary inertia for beam nodes (zero inertia: a node without rotations).
// `force` and `moment` hold external minus internal at time t.
#include <cstdint>
#include <vector>

#include "demix/core/vec3.hpp"
#include "demix/fem/material.hpp"

namespace demix {

enum : std::uint8_t { kFixX = 1, kFixY = 2, kFixZ = 4, kFixTranslation = 7, kFixRotation = 8 };

struct FeNodes {
  std::vector<Vec3> position, initialPosition;
  std::vector<Vec3> velocity;         ///< at t - dt/2 [m/s]
  std::vector<Vec3> force;            ///< [N]
  std::vector<double> mass;           ///< lumped [kg]
  std::vector<Mat3> rotation;         ///< from the reference configuration
  std::vector<Vec3> angularVelocity;  ///< at t - dt/2 [rad/s]
  std::vector<Vec3> moment;           ///< [N m]
  std::vector<double> rotaryInertia;  ///< lumped, isotropic [kg m^2]
  std::vector<std::uint8_t> fixed;    ///< kFix* bits
  std::vector<int> body;              ///< rigid body moving the node, or -1
  std::vector<int> tie;               ///< node this one is welded to (moves with it), or -1

  std::size_t size() const { return position.size(); }
  int add(const Vec3& x) {
    position.push_back(x);
    initialPosition.push_back(x);
    velocity.push_back(Vec3::Zero());
    force.push_back(Vec3::Zero());
    mass.push_back(0);
    rotation.push_back(Mat3::Identity());
    angularVelocity.push_back(Vec3::Zero());
    moment.push_back(Vec3::Zero());
    rotaryInertia.push_back(0);
    fixed.push_back(0);
    body.push_back(-1);
    tie.push_back(-1);
    return int(position.size()) - 1;
  }
};

}  // namespace demix
