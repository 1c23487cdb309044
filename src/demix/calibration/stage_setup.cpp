#include "demix/calibration/stage_setup.hpp"

#include "demix/core/error.hpp"
#include "demix/solver/scenario_setup.hpp"

namespace demix {

ElasticStage elasticStage(const Scenario& s) {
  if (!s.material.youngModulus || !s.material.poissonRatio)
    throw InputError(s.path + ": keys 'material.young_modulus' and 'material.poisson_ratio' are the calibration targets");
  Scenario forTest = s;
  if (forTest.loading.test == LoadingTest::None) forTest.loading.test = LoadingTest::Compression;
  if (forTest.loading.test == LoadingTest::Shear || forTest.loading.test == LoadingTest::Zones)
    throw InputError(s.path + ": key 'loading.test': alpha, beta, gamma are identified in a uniaxial test (compression "
                     "or tension); a zones scenario identifies xi (calibration.fracture_energy, crack_area, pull) or T "
                     "(calibration.tensile_strength, press)");
  ElasticStage e;
  e.test = labTestSpec(forTest);
  e.targets.youngModulus = *s.material.youngModulus;
  e.targets.poissonRatio = *s.material.poissonRatio;
  e.targets.tolerance = s.calibration.tolerance;
  e.targets.maxIterations = s.calibration.maxIterations;
  return e;
}

LabTestSpec strengthStageTest(const Scenario& s, const LabTestSpec& elasticTest) {
  LabTestSpec comp = elasticTest;
  comp.strain = -s.calibration.strengthStrain;
  comp.transits = s.calibration.strengthTransits;
  comp.stopAfterPeak = 0.7;  // past the peak: the softening branch is not what C0 is identified on
  return comp;
}

LabTestSpec directTensionStageTest(const Scenario& s, const LabTestSpec& elasticTest) {
  LabTestSpec tension = elasticTest;
  tension.strain = s.calibration.fractureStrain;
  tension.transits = s.calibration.fractureTransits;
  tension.stopAfterPeak = 0.7;
  return tension;
}

}  // namespace demix
