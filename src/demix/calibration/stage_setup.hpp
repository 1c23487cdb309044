#pragma once
// What the elastic and strength stages of `demix calibrate` take from a
// scenario: the command line and the Python module both start here.
#include "demix/calibration/elastic_calibration.hpp"
#include "demix/io/scenario.hpp"
#include "demix/solver/lab_test.hpp"

namespace demix {

/// The uniaxial test (compression unless loading.test says tension) and
/// the E, nu targets of the elastic stage. InputError for a scenario
/// without young_modulus and poisson_ratio, or with a shear or zones test.
struct ElasticStage {
  LabTestSpec test;
  ElasticTargets targets;
};
ElasticStage elasticStage(const Scenario& s);

/// The compression to failure of the strength stage (C0), from the
/// elastic stage's test and the scenario's [calibration] strength keys.
LabTestSpec strengthStageTest(const Scenario& s, const LabTestSpec& elasticTest);

/// The direct tension to the peak of the T stage: the softening stage's
/// ramp (fracture_strain over fracture_transits), stopped past the peak.
LabTestSpec directTensionStageTest(const Scenario& s, const LabTestSpec& elasticTest);

}  // namespace demix
