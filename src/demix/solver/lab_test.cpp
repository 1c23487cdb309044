#include "demix/solver/lab_test.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "demix/core/error.hpp"
#include "demix/dem/time_step.hpp"

namespace demix {

namespace {

const char* faceName(int axis, bool hi) {
  static const char* names[3][2] = {{"xmin", "xmax"}, {"ymin", "ymax"}, {"zmin", "zmax"}};
  return names[axis][hi ? 1 : 0];
}

// The first particle with a non-finite or the largest velocity.
int worstParticle(const Particles& p) {
  int worst = 0;
  double vmax = -1;
  for (std::size_t i = 0; i < p.size(); ++i) {
    double v = p.velocity[i].squaredNorm() + p.position[i].squaredNorm();
    if (!std::isfinite(v)) return int(i);
    if (p.velocity[i].squaredNorm() > vmax) {
      vmax = p.velocity[i].squaredNorm();
      worst = int(i);
    }
  }
  return worst;
}

}  // namespace

LabTestResult runLabTest(const Assembly& sample, const MicroMacroParams& material, const LabTestSpec& spec,
                         const DemControls& c, const LabObserver& obs) {
  validate(material);
  if (sample.size() < 8) throw InputError("the sample has too few DEs for a test (" + std::to_string(sample.size()) + ")");
  if (!(c.timeStepSafety > 0 && c.timeStepSafety <= 1))
    throw InputError("dem.time_step_safety must lie in (0, 1], got " + std::to_string(c.timeStepSafety));
  Particles p = Particles::fromAssembly(sample, c.density);
  CohesiveLinks links = createLinks(p, c.interactionRange, material);

  Box3 box;
  double rmax = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    box.extend(p.position[i] - Vec3::Constant(p.radius[i]));
    box.extend(p.position[i] + Vec3::Constant(p.radius[i]));
    rmax = std::max(rmax, p.radius[i]);
  }
  const int a = spec.axis;
  const double length = box.size()[a];
  const double thickness = spec.zoneThickness > 0 ? spec.zoneThickness : 2 * rmax;
  const double wave = std::sqrt(material.youngModulus / c.density);
  const double ramp = spec.duration > 0 ? spec.duration : spec.transits * length / wave;

  std::vector<ZoneSpec> specs;
  const Vec3 centre = 0.5 * (box.lo + box.hi);
  auto slab = [&](const char* name, int axis, bool hi) {
    ZoneSpec z;
    z.name = name;
    z.face = faceName(axis, hi);
    z.thickness = thickness;
    z.duration = ramp;
    z.centre = centre;
    z.source = "loading";
    return z;
  };
  if (spec.kind == LabTestSpec::Kind::Uniaxial) {
    // Both ends move half the elongation along the axis; lateral motion free.
    for (int side = 0; side < 2; ++side) {
      ZoneSpec z = slab(side ? "top" : "bottom", a, side == 1);
      z.imposed = {false, false, false};
      z.imposed[a] = true;
      z.displacement[a] = (side ? 0.5 : -0.5) * spec.strain * length;
      specs.push_back(z);
    }
  } else {
    // Pure shear imposed on every face: u = H (x0 - centre) with
    // H(d, a) = H(a, d) = gamma / 2, so the sample deforms homogeneously.
    Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
    H(spec.shearDirection, a) = H(a, spec.shearDirection) = 0.5 * spec.strain;
    specs.push_back(slab("bottom", a, false));
    specs.push_back(slab("top", a, true));
    for (int b = 0; b < 3; ++b)
      if (b != a)
        for (int side = 0; side < 2; ++side) specs.push_back(slab(faceName(b, side == 1), b, side == 1));
    for (auto& z : specs) z.gradient = H;
  }
  std::vector<Zone> zones;
  for (const auto& s : specs) zones.push_back(makeZone(s, p, nullptr));

  TimeStepEstimate crit = criticalTimeStep(p, links);
  const double dt = c.timeStep > 0 ? c.timeStep : c.timeStepSafety * crit.critical;
  const double total = ramp * (1 + spec.hold);
  const long steps = std::max(1L, long(std::ceil(total / dt)));

  LabTestResult r;
  r.timeStep = dt;
  r.criticalTimeStep = crit.critical;
  r.timeStepRotational = crit.rotational;
  r.particles = p.size();
  r.links = links.size();
  DemSolver solver(std::move(p), std::move(links), std::move(zones), dt);

  auto stressNow = [&](const DemSolver& s) {
    const Zone& bottom = s.zones()[0];
    const Zone& top = s.zones()[1];
    if (spec.kind == LabTestSpec::Kind::Uniaxial) return 0.5 * (top.reaction[a] - bottom.reaction[a]) / top.area;
    // Shear traction on the two faces normal to the axis, averaged.
    return 0.5 * (top.reaction[spec.shearDirection] - bottom.reaction[spec.shearDirection]) / top.area;
  };
  const long sampleEvery = std::max(1L, steps / std::max(1, c.samples));
  const long frameEvery = c.frames > 0 ? std::max(1L, steps / c.frames) : 0;
  const double energyFloor = 1e-30;
  double initialEnergy = 0;
  int frame = 0;
  for (long s = 1; s <= steps; ++s) {
    solver.step();
    const bool sampleNow = s % sampleEvery == 0 || s == steps;
    if (sampleNow || s % 1000 == 0) {
      Energies e = solver.energies();
      // Unstable: a NaN, or more energy in the sample than was put in.
      const double inside = e.kinetic + e.elastic;
      if (!std::isfinite(inside) || inside > 2.0 * (std::abs(e.work) + initialEnergy) + 1e-9) {
        const int i = worstParticle(solver.particles());
        throw std::runtime_error("the run went unstable at step " + std::to_string(s) + " (t = " +
                                 std::to_string(solver.time()) + " s) near DE " + std::to_string(i) +
                                 ": energy " + std::to_string(inside) + " J against work " +
                                 std::to_string(e.work) + " J; reduce dem.time_step or dem.time_step_safety");
      }
      const double ratio = e.kinetic / std::max(e.elastic, energyFloor);
      if (solver.time() > 0.5 * ramp) r.maxKineticToElastic = std::max(r.maxKineticToElastic, ratio);
      if (sampleNow && obs.sample) {
        const double nominal = spec.strain * solver.zones()[1].profile(solver.time());
        obs.sample(solver, {nominal, stressNow(solver), e});
      }
      if (s == steps) r.kineticToElastic = ratio;
    }
    if (frameEvery && (s % frameEvery == 0 || s == steps) && obs.frame) obs.frame(solver, frame++);
    if (obs.progress && (s % 256 == 0 || s == steps)) obs.progress(s, steps);
  }

  // Moduli from the interior: the loaded slabs are excluded from the fit.
  std::vector<char> interior(solver.particles().size(), 1);
  for (const auto& z : solver.zones())
    for (int i : z.members) interior[i] = 0;
  r.fit = fitStrain(solver.particles(), interior);
  r.stress = stressNow(solver);
  r.steps = steps;
  r.duration = solver.time();
  if (spec.kind == LabTestSpec::Kind::Uniaxial) {
    const double ea = r.fit.strain(a, a);
    r.strain = ea;
    r.youngModulus = r.stress / ea;
    r.poissonRatio = -0.5 * (r.fit.strain((a + 1) % 3, (a + 1) % 3) + r.fit.strain((a + 2) % 3, (a + 2) % 3)) / ea;
  } else {
    r.strain = 2 * r.fit.strain(a, spec.shearDirection);
    r.shearModulus = r.stress / r.strain;
  }
  return r;
}

}  // namespace demix
