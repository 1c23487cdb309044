#include "demix/coupling/fe_setup.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "demix/core/error.hpp"

namespace demix {

double touchDistance(const FeModel& fe, const FePart& part, const Vec3& d, const Particles& p) {
  // Footprint: the part's box in the plane normal to d (axes u, w).
  const Vec3 u = d.unitOrthogonal(), w = d.cross(u);
  double lead = -1e300, ulo = 1e300, uhi = -1e300, wlo = 1e300, whi = -1e300;
  for (int i = part.firstNode; i < part.firstNode + part.nodeCount; ++i) {
    const Vec3& x = fe.nodes.position[i];
    lead = std::max(lead, x.dot(d));
    ulo = std::min(ulo, x.dot(u)), uhi = std::max(uhi, x.dot(u));
    wlo = std::min(wlo, x.dot(w)), whi = std::max(whi, x.dot(w));
  }
  double t = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3& c = p.position[i];
    const double cu = c.dot(u), cw = c.dot(w);
    if (cu < ulo || cu > uhi || cw < wlo || cw > whi) continue;
    const double back = c.dot(d) - p.radius[i];
    if (back > lead - p.radius[i]) t = std::min(t, back - lead);
  }
  return t;
}

Vec3 FeProbe::meanDisplacement(const FeModel& fe) const {
  Vec3 u = Vec3::Zero();
  for (int i : nodes) u += fe.nodes.position[i] - fe.nodes.initialPosition[i];
  return nodes.empty() ? u : Vec3(u / double(nodes.size()));
}

std::vector<FeProbe> resolveProbes(const FeModel& fe, const std::vector<FeProbeSpec>& specs) {
  std::vector<FeProbe> out;
  for (const FeProbeSpec& sp : specs) {
    const std::string where = "fem.probe '" + sp.name + "'";
    const FePart* part = fe.part(sp.part);
    if (!part) throw InputError(where + ": key 'part': no FE part is named '" + sp.part + "'");
    FeProbe p;
    p.name = sp.name;
    p.part = int(part - fe.parts.data());
    if (sp.nodes == "nearest") {  // the one node nearest `at`: a deflection at a point
      if (!sp.at) throw InputError(where + ": nodes = \"nearest\" needs the point 'at'");
      const auto all = fe.nodesOf(*part, "all", where);
      p.nodes = {*std::min_element(all.begin(), all.end(), [&](int a, int b) {
        return (fe.nodes.initialPosition[a] - *sp.at).norm() < (fe.nodes.initialPosition[b] - *sp.at).norm();
      })};
    } else {
      p.nodes = fe.nodesOf(*part, sp.nodes, where + ": key 'nodes'");
    }
    if (sp.at && part->kind == FePart::Kind::Bar) {
      double best = 1e300;
      for (int e = part->firstElement; e < part->firstElement + part->elementCount; ++e) {
        const Vec3 mid = 0.5 * (fe.nodes.initialPosition[fe.beams.nodes[e][0]] + fe.nodes.initialPosition[fe.beams.nodes[e][1]]);
        if ((mid - *sp.at).norm() < best) best = (mid - *sp.at).norm(), p.element = e;
      }
    } else if (sp.at && sp.nodes != "nearest") {
      throw InputError(where + ": key 'at': element forces are probed on bars (or give nodes = \"nearest\")");
    }
    out.push_back(std::move(p));
  }
  return out;
}

FeModel buildFem(const FemSection& s, const Particles& particles, const Vec3& gravity) {
  FeModel fe;
  fe.gravity = gravity;
  fe.damping = s.damping;
  auto material = [&](const std::string& where, const std::string& name) {
    for (std::size_t k = 0; k < s.materials.size(); ++k)
      if (s.materials[k].name == name) return int(k);
    throw InputError(where + ": key 'material': no [[fem.material]] is named '" + name + "'");
  };
  for (const FeMaterial& m : s.materials) fe.addMaterial(m, "fem.material '" + m.name + "'");
  for (const FeBarSpec& b : s.bars)
    fe.addBar(b.name, b.points, b.diameter, b.elementSize, material("fem.bar '" + b.name + "'", b.material), b.rings,
              b.sectors);
  for (const FeSolidSpec& sp : s.solids) {
    const std::string where = std::string(sp.rigid ? "fem.rigid" : "fem.solid") + " '" + sp.name + "'";
    const int mat = material(where, sp.material);
    TetMesh mesh;
    if (!sp.meshFile.empty()) mesh = readGmshFile(sp.meshFile);
    else {
      mesh = meshShape(sp.shape, sp.elementSize);
      // Gmsh numbers the nodes of some shapes differently from one process
      // to the next (its order follows heap addresses): a restart must
      // rebuild the very same FE model, so the numbering is made canonical.
      mesh.sortCanonically();
      const Mat3 R = (Eigen::AngleAxisd(sp.rotation.z(), Vec3::UnitZ()) * Eigen::AngleAxisd(sp.rotation.y(), Vec3::UnitY()) *
                      Eigen::AngleAxisd(sp.rotation.x(), Vec3::UnitX()))
                         .toRotationMatrix();
      for (Vec3& x : mesh.nodes) x = R * x + sp.origin;
    }
    const int k = fe.addSolid(sp.name, mesh, mat, sp.rigid);
    FePart& part = fe.parts[k];
    if (sp.touch) {
      const Vec3 d = sp.touch->normalized();
      const double t = touchDistance(fe, part, d, particles);
      if (!std::isfinite(t))
        throw InputError(where + ": key 'touch': no DE lies ahead of the part along [" + std::to_string(d.x()) + ", " +
                         std::to_string(d.y()) + ", " + std::to_string(d.z()) + "]");
      for (int i = part.firstNode; i < part.firstNode + part.nodeCount; ++i) {
        fe.nodes.position[i] += t * d;
        fe.nodes.initialPosition[i] += t * d;
      }
      if (part.body >= 0) fe.bodies[part.body].centre += t * d;  // tets keep their shape: a translation
    }
    fe.setVelocity(part, sp.velocity);
  }
  for (const FeDriveSpec& d : s.drives) {
    const std::string where = "fem.drive '" + d.name + "'";
    const FePart* part = fe.part(d.part);
    if (!part) throw InputError(where + ": key 'part': no FE part is named '" + d.part + "'");
    NodeDrive drive;
    drive.name = d.name;
    drive.velocity = d.velocity;
    drive.displacementMode = d.displacementMode;
    drive.ramp = d.ramp;
    drive.axes = d.axes;
    drive.fixRotation = d.fixRotation;
    if (part->body >= 0) {
      if (d.nodes != "all") throw InputError(where + ": key 'nodes': a rigid body is driven as a whole (nodes = \"all\")");
      drive.body = part->body;
    } else {
      drive.nodes = fe.nodesOf(*part, d.nodes, where + ": key 'nodes'");
    }
    fe.drives.push_back(std::move(drive));
  }
  for (const FeTieSpec& t : s.ties) {
    const std::string where = "fem.tie '" + t.bar + "' -> '" + t.part + "'";
    const FePart* bar = fe.part(t.bar);
    const FePart* target = fe.part(t.part);
    double tolerance = t.tolerance;
    if (!(tolerance > 0))
      for (const FeBarSpec& b : s.bars)
        if (b.name == t.bar) tolerance = 0.5 * b.elementSize;
    for (int node : fe.nodesOf(*bar, t.end, where)) fe.tie(node, *target, tolerance, where);
  }
  return fe;
}

}  // namespace demix
