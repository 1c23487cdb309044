#pragma once
// Building a scenario's FE model next to its DEs: meshes of the parts,
// materials by name, drives, initial velocities, and parts slid onto the
// sample (`touch`).
#include "demix/dem/particles.hpp"
#include "demix/fem/fe_model.hpp"
#include "demix/fem/fe_spec.hpp"

namespace demix {

/// Throws InputError naming the part and key for bad input.
FeModel buildFem(const FemSection& spec, const Particles& particles, const Vec3& gravity);

/// A resolved probe: the nodes to average, and a bar element (or -1).
struct FeProbe {
  std::string name;
  std::vector<int> nodes;
  int part = -1;     ///< into FeModel::parts
  int element = -1;
  Vec3 meanDisplacement(const FeModel& fe) const;
};
/// Throws InputError naming the probe for an unknown node set.
std::vector<FeProbe> resolveProbes(const FeModel& fe, const std::vector<FeProbeSpec>& specs);

/// The distance to slide `part` along unit `direction` until its leading
/// face (flat, normal to the direction) touches the first DE inside its
/// footprint; +inf if no DE lies ahead of it.
double touchDistance(const FeModel& fe, const FePart& part, const Vec3& direction, const Particles& p);

}  // namespace demix
