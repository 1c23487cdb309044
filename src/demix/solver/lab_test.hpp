#pragma once
// Virtual laboratory tests on a DE sample in the elastic regime: uniaxial
// compression/tension (slabs of DEs at two opposite faces move along the
// axis, free laterally) and pure shear (the affine shear field imposed on
// slabs at all faces), loaded slowly, with the quasi-static check of the seed (kinetic
// energy small against elastic energy). Used by `demix run` and by the
// calibration.
#include <functional>
#include <memory>
#include <vector>

#include "demix/analysis/fragments.hpp"
#include "demix/analysis/strain_fit.hpp"
#include "demix/dem/laws/elastic_link.hpp"
#include "demix/packing/assembly.hpp"
#include "demix/solver/time_loop.hpp"

namespace demix {

struct LabTestSpec {
  enum class Kind { Uniaxial, Shear } kind = Kind::Uniaxial;
  int axis = 2;               ///< uniaxial: loading axis; shear: normal of the sheared faces
  int shearDirection = 0;     ///< shear: direction of the top face's displacement
  double strain = -1e-4;      ///< uniaxial: dL / L (negative: compression); shear: engineering gamma = 2 eps
  double duration = 0;        ///< ramp [s]; 0: `transits` P-wave transits over the sample
  double transits = 20;       ///< [-]
  double hold = 0.0;          ///< extra time after the ramp, as a fraction of it [-]
  double zoneThickness = 0;   ///< loaded slabs [m]; 0: 2 Rmax
  double stopAfterPeak = 0;   ///< end once |stress| fell below this fraction of its peak (0: never) [-]
};

/// A uniaxial test that broke links fits E and nu on its elastic part: at
/// the last sample before the peak whose |stress| is at most this share of
/// the peak's. At the end of the run they would measure the failure.
constexpr double kElasticWindowShare = 0.4;

struct LabTestResult {
  /// Where E and nu were fitted: at the end of the run; for a uniaxial test
  /// that broke links, at the end of the elastic window (its stress and
  /// strain below); or nowhere, when no sample came before the window's end
  /// (E and nu are then NaN, and summary.json leaves them out).
  enum class ModuliAt { End, ElasticWindow, Nowhere } moduliAt = ModuliAt::End;
  double windowStress = 0, windowStrain = 0;  ///< where the elastic window ends [Pa, -]
  double youngModulus = 0;   ///< sigma / eps along the axis (uniaxial) [Pa]
  double poissonRatio = 0;   ///< -eps_lateral / eps_axial (uniaxial) [-]
  double shearModulus = 0;   ///< tau / (2 eps_xz) (shear) [Pa]
  double stress = 0;         ///< axial (or shear) stress from the zone reactions [Pa]
  /// Its mean over the last tenth of the samples: what is left of the load
  /// once the free vibrations (nothing damps them) average out [Pa]
  double meanStressAtEnd = 0;
  double strain = 0;         ///< fitted axial strain (or engineering shear strain) [-]
  double kineticToElastic = 0;     ///< at the end of the run [-]
  double maxKineticToElastic = 0;  ///< over the second half of the ramp and the hold [-]
  double timeStep = 0, criticalTimeStep = 0;
  double leastCriticalTimeStep = 0;  ///< of the rechecks in the run (infinite: none)
  std::string timeStepLimit;  ///< what set the critical step
  long steps = 0;
  double duration = 0;
  std::size_t particles = 0, links = 0;
  StrainFit fit;
  double peakStress = 0;          ///< largest |stress| over the run, with its sign [Pa]
  double strainAtPeak = 0;        ///< imposed nominal strain there [-]
  std::size_t brokenLinks = 0;    ///< at the end (with fracture)
  std::size_t brokenInShear = 0;  ///< of them, by the shear criterion
  FragmentTables fragments;       ///< at the end (with fracture)
  double dissipated = 0;          ///< work of the zones minus elastic and kinetic energy, at the end [J]
  double area = 0;                ///< of a loaded face (uniaxial: the cross-section) [m^2]
};

/// What an observer sees: the solver after a step, and the test's own figures.
struct LabSample {
  double nominalStrain;  ///< imposed so far [-]
  double stress;         ///< from the reactions [Pa]
  Energies energy;
};

struct LabObserver {
  std::function<void(const Model&, const LabSample&)> sample;  ///< `samples` times
  std::function<void(const Model&, int frame)> frame;          ///< `frames` times
  std::function<void(long step, long total, double time)> progress;
};

/// A lab test, built and then stepped: by its own run (runLabTest), or a
/// step at a time (Python), with the same bits. Holds the Model.
class LabTest {
 public:
  /// Builds the sample's Model with its loaded slabs and decides the time
  /// step; throws InputError for bad parameters.
  LabTest(const Assembly& sample, const MicroMacroParams& material, const LabTestSpec& spec,
          const DemControls& controls, LabObserver observer = {});
  ~LabTest();
  LabTest(const LabTest&) = delete;
  LabTest& operator=(const LabTest&) = delete;

  Model& model() { return *solver_; }
  const Model& model() const { return *solver_; }
  /// Up to `n` more steps (fewer at the end or after the peak's stop); the
  /// steps taken. std::runtime_error with the step and the particle when
  /// the run goes unstable.
  long advance(long n);
  bool done() const;
  long totalSteps() const;
  const ThreadTuner& threads() const;  ///< the loop's threads (chosen in the loop, or as given)
  /// The figures of the test at its end (or where the steps stopped).
  LabTestResult result() const;

 private:
  double stressNow(const Model& m) const;
  struct Sampled {
    double stress;
    StrainFit fit;
  };
  LabTestSpec spec_;
  LabObserver observer_;
  double ramp_ = 0;
  bool canFail_ = false;
  LabTestResult r_;
  std::vector<char> interior_;     // DEs outside the loaded slabs: the moduli's fit
  std::vector<Sampled> beforePeak_;  // each new peak's fit, for the elastic window
  TrailingMean<double> endStress_;
  std::unique_ptr<Model> solver_;
  std::unique_ptr<TimeLoop> loop_;
};

/// A whole lab test. Throws InputError for bad parameters; std::runtime_error
/// with the step and the particle when the run goes unstable.
LabTestResult runLabTest(const Assembly& sample, const MicroMacroParams& material, const LabTestSpec& spec,
                         const DemControls& controls, const LabObserver& observer = {});

}  // namespace demix
