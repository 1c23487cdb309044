#include "demix/solver/lab_test.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "demix/analysis/fragments.hpp"
#include "demix/core/error.hpp"
#include "demix/dem/time_step.hpp"
#include "demix/parallel/communicator.hpp"
#include "demix/solver/time_loop.hpp"

namespace demix {

namespace {

const char* faceName(int axis, bool hi) {
  static const char* names[3][2] = {{"xmin", "xmax"}, {"ymin", "ymax"}, {"zmin", "zmax"}};
  return names[axis][hi ? 1 : 0];
}

}  // namespace

LabTest::LabTest(const Assembly& sample, const MicroMacroParams& material, const LabTestSpec& spec,
                 const DemControls& c, LabObserver obs)
    : spec_(spec), observer_(std::move(obs)), endStress_(std::size_t(c.samples / 10), 0.0) {
  if (sample.size() < 8) throw InputError("the sample has too few DEs for a test (" + std::to_string(sample.size()) + ")");
  DemSetup setup = prepareDem(sample, material, c);
  Particles& p = setup.particles;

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
  ramp_ = ramp;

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

  LabTestResult& r = r_;
  r.particles = p.size();
  r.links = setup.links.size();
  solver_ = std::make_unique<Model>(std::move(setup.particles), std::move(setup.links), std::move(zones));
  Model& solver = *solver_;
  if (setup.contacts) solver.enableContacts(*setup.contacts);
  solver.configure(c.contributorKeys);
  const TimeStepChoice choice = solver.decideTimeStep(c.timeStep, c.timeStepSafety, c.timeStepBound);
  const double dt = choice.timeStep;
  solver.distribute(Communicator::world(), c.rebalanceAbove);
  const double total = ramp * (1 + spec.hold);
  const long steps = std::max(1L, long(std::ceil(total / dt)));
  r.timeStep = dt;
  r.criticalTimeStep = choice.critical.step;
  r.timeStepLimit = choice.critical.limitedBy;

  // Moduli from the interior: the loaded slabs are excluded from the fit.
  interior_.assign(solver.particles().size(), 1);
  for (const auto& z : solver.zones())
    for (int i : z.members) interior_[i] = 0;
  // A test that can fail keeps each sample's fit until the peak, to fit the
  // moduli on its elastic part (kElasticWindowShare).
  canFail_ = spec.kind == LabTestSpec::Kind::Uniaxial && solver.links().canBreak();
  LoopHooks hooks;
  hooks.sample = [this](const Model& solver, const Energies& e) {
    LabTestResult& r = r_;
    const double ratio = e.kinetic / std::max(e.elastic, 1e-30);
    if (solver.time() > 0.5 * ramp_) r.maxKineticToElastic = std::max(r.maxKineticToElastic, ratio);
    r.kineticToElastic = ratio;  // the last sample is at the end
    const double nominal = spec_.strain * solver.zones()[1].profile(solver.time()), stress = stressNow(solver);
    if (std::abs(stress) > std::abs(r.peakStress)) {
      r.peakStress = stress;
      r.strainAtPeak = nominal;
      if (canFail_) beforePeak_.push_back({stress, fitStrain(solver.particles(), interior_)});
    }
    endStress_.add(stress);
    if (observer_.sample) observer_.sample(solver, {nominal, stress, e});
  };
  hooks.frame = observer_.frame;
  hooks.progress = observer_.progress;
  if (spec.stopAfterPeak > 0)
    hooks.stop = [this] { return std::abs(stressNow(*solver_)) < spec_.stopAfterPeak * std::abs(r_.peakStress); };
  hooks.recheckStep = c.timeStepBound == TimeStepBound::Spectral;
  loop_ = std::make_unique<TimeLoop>(solver, steps, c.samples, c.frames, std::move(hooks));
}

LabTest::~LabTest() = default;

double LabTest::stressNow(const Model& s) const {
  const Zone& bottom = s.zones()[0];
  const Zone& top = s.zones()[1];
  if (spec_.kind == LabTestSpec::Kind::Uniaxial)
    return 0.5 * (top.reaction[spec_.axis] - bottom.reaction[spec_.axis]) / top.area;
  // Shear traction on the two faces normal to the axis, averaged.
  return 0.5 * (top.reaction[spec_.shearDirection] - bottom.reaction[spec_.shearDirection]) / top.area;
}

long LabTest::advance(long n) { return loop_->advance(n); }
bool LabTest::done() const { return loop_->done(); }
long LabTest::totalSteps() const { return loop_->total(); }
const ThreadTuner& LabTest::threads() const { return loop_->threads(); }

LabTestResult LabTest::result() const {
  solver_->synchronise(true);
  const Model& solver = *solver_;
  const LabTestSpec& spec = spec_;
  const int a = spec.axis;
  LabTestResult r = r_;
  r.fit = fitStrain(solver.particles(), interior_);
  r.stress = stressNow(solver);
  r.meanStressAtEnd = endStress_.mean();
  r.area = solver.zones()[1].area;
  const Energies e = solver.energies();
  r.dissipated = e.work - e.elastic - e.kinetic;
  if (solver.links().canBreak()) {
    r.brokenLinks = solver.links().fracture.n_broken();
    r.brokenInShear = solver.links().fracture.n_broken(kBrokenInShear);
    r.fragments = fragmentTables(solver.links(), solver.particles());
  }
  r.steps = loop_->step();
  r.leastCriticalTimeStep = loop_->leastCriticalStep();
  r.duration = solver.time();
  if (spec.kind == LabTestSpec::Kind::Uniaxial) {
    const auto moduli = [&](double stress, const StrainFit& f) {
      const double ea = f.strain(a, a);
      r.youngModulus = stress / ea;
      r.poissonRatio = -0.5 * (f.strain((a + 1) % 3, (a + 1) % 3) + f.strain((a + 2) % 3, (a + 2) % 3)) / ea;
      return ea;
    };
    r.strain = moduli(r.stress, r.fit);
    if (canFail_ && r.brokenLinks > 0) {
      // The stress grew through beforePeak: the last sample within the window.
      const double limit = kElasticWindowShare * std::abs(r.peakStress);
      auto last = std::find_if(beforePeak_.rbegin(), beforePeak_.rend(),
                               [&](const Sampled& s) { return std::abs(s.stress) <= limit; });
      if (last != beforePeak_.rend()) {
        r.moduliAt = LabTestResult::ModuliAt::ElasticWindow;
        r.windowStress = last->stress;
        r.windowStrain = moduli(last->stress, last->fit);
      } else {
        r.moduliAt = LabTestResult::ModuliAt::Nowhere;
        r.youngModulus = r.poissonRatio = std::nan("");
      }
    }
  } else {
    r.strain = 2 * r.fit.strain(a, spec.shearDirection);
    r.shearModulus = r.stress / r.strain;
  }
  return r;
}

LabTestResult runLabTest(const Assembly& sample, const MicroMacroParams& material, const LabTestSpec& spec,
                         const DemControls& c, const LabObserver& obs) {
  LabTest test(sample, material, spec, c, obs);
  test.advance(test.totalSteps());
  return test.result();
}

}  // namespace demix
