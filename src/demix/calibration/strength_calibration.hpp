#pragma once
// Identification of the strength parameters after alpha, beta, gamma:
// the local tensile strength T from a direct tensile strength, the
// softening factor xi from a target fracture energy G_f (direct tension
// to separation), then the cohesion C0 from a target compressive strength.
// The seed names sigma_c, sigma_t and G_f as the macroscopic targets. G_f
// is measured either in an unnotched lab test or, better for a crack that
// runs, on a notched sample pulled apart by zones (docs/fracture.md). G_f
// depends almost only on T and xi; in our packings sigma_c depends on C0
// and, once lateral splitting governs, on T and xi (docs/calibration.md).
#include <functional>
#include <vector>

#include "demix/solver/lab_test.hpp"
#include "demix/solver/zone_run.hpp"

namespace demix {

struct StrengthStep {
  double cohesion;      ///< C0 tried [Pa]
  double peakStress;    ///< |peak| of the compression test [Pa]
  long steps;
};

struct StrengthCalibration {
  double cohesion = 0;            ///< identified C0 [Pa]
  double compressiveStrength = 0; ///< measured with it [Pa]
  bool converged = false;
  bool saturated = false;  ///< sigma_c no longer grows with C0 (T governs)
  std::vector<StrengthStep> history;
};

/// Secant iterations on log C0 until |sigma_c - target| <= tolerance target.
/// `test` must be a compression test driven past the peak.
StrengthCalibration calibrateCohesion(const Assembly& sample, const MicroMacroParams& elastic,
                                      const LabTestSpec& test, const DemControls& controls, double target,
                                      double tolerance, int maxIterations,
                                      const std::function<void(const StrengthStep&)>& onStep = {});

struct DirectTensionStep {
  double tensileStrength;  ///< T tried [Pa]
  double peakStress;       ///< peak of the tension test [Pa]
  long steps;
};

struct DirectTensionCalibration {
  double tensileStrength = 0;        ///< identified T [Pa]
  double directTensileStrength = 0;  ///< measured with it [Pa]
  bool converged = false;
  std::vector<DirectTensionStep> history;
};

/// Secant iterations on log T, C0 and xi held, until the peak of a direct
/// tension test is within tolerance of the target. The peak is nearly
/// proportional to T; it also grows with xi (docs/calibration.md).
DirectTensionCalibration calibrateDirectTension(const Assembly& sample, const MicroMacroParams& elastic,
                                                const LabTestSpec& test, const DemControls& controls, double target,
                                                double tolerance, int maxIterations,
                                                const std::function<void(const DirectTensionStep&)>& onStep = {});

struct SofteningStep {
  double softening;       ///< xi tried [-]
  double fractureEnergy;  ///< G_f measured with it [J/m^2]
  long steps;
};

struct SofteningCalibration {
  double softening = 0;       ///< identified xi [-]
  double fractureEnergy = 0;  ///< measured with it [J/m^2]
  bool converged = false;
  bool outOfReach = false;    ///< even the smallest xi tried dissipates more than the target
  std::vector<SofteningStep> history;
};

/// The smallest xi the identification tries.
inline constexpr double kSmallestSoftening = 0.1;

/// G_f of a uniaxial tension test run to separation: the energy it
/// dissipated over the cross-section. Throws InputError when the sample
/// still carries load (the measure would miss what its links have left).
double fractureEnergy(const LabTestResult& tension);

/// Secant iterations on log(1 + xi) -- G_f of a link that breaks is
/// proportional to 1 + xi -- until |G_f - target| <= tolerance target.
/// `test` must be a tension test driven far enough to separate the sample.
SofteningCalibration calibrateSoftening(const Assembly& sample, const MicroMacroParams& elastic,
                                        const LabTestSpec& test, const DemControls& controls, double target,
                                        double tolerance, int maxIterations,
                                        const std::function<void(const SofteningStep&)>& onStep = {});

struct TensionSofteningStep {
  double tensileStrength;  ///< T tried [Pa]
  double softening;        ///< xi tried [-]
  double peakStress;       ///< the direct tensile strength it gave [Pa]
  double fractureEnergy;   ///< G_f it gave [J/m^2]
  long steps;
};

struct TensionSofteningCalibration {
  double tensileStrength = 0, softening = 0;        ///< identified
  double directTensileStrength = 0, fractureEnergy = 0;  ///< measured with them
  bool converged = false;
  bool outOfReach = false;  ///< even the smallest xi gives a G_f / f_t^2 above the target's
  std::vector<TensionSofteningStep> history;
};

/// T and xi together, for a direct tensile strength f_t and a fracture
/// energy G_f, from one tension to separation per test: f_t grows as T and
/// G_f as T^2, so G_f / f_t^2 (the characteristic length E G_f / f_t^2
/// over E) depends on xi alone. Secant steps on log(1 + xi) for that ratio;
/// T rescaled by the target over the measured f_t after every test.
TensionSofteningCalibration calibrateTensionAndSoftening(const Assembly& sample, const MicroMacroParams& elastic,
                                                         const LabTestSpec& test, const DemControls& controls,
                                                         double tensileTarget, double tensileTolerance,
                                                         double energyTarget, double energyTolerance, int maxIterations,
                                                         const std::function<void(const TensionSofteningStep&)>& onStep = {});

/// A notched sample pulled apart by zones: one crack runs through the
/// ligament, so the energy the run dissipated over that area is G_f.
struct NotchedTension {
  ZoneLoading loading;
  std::string pull;       ///< the zone that pulls; its force shows the separation
  double crackArea = 0;   ///< the ligament [m^2]
};

/// G_f of a notched tension run: (work - elastic - kinetic energy at the
/// end) / crack area. Throws InputError while the pulling zone still
/// carries 5 % of its peak force, or if no zone has that name.
double fractureEnergy(const ZoneRunResult& run, const std::string& pull, double crackArea);

/// The same identification on a notched sample (`mesh`, may be null,
/// resolves zones given by physical group; `hooks` go to every run).
SofteningCalibration calibrateSoftening(const Assembly& sample, const MicroMacroParams& elastic,
                                        const NotchedTension& test, const DemControls& controls, double target,
                                        double tolerance, int maxIterations, const TetMesh* mesh,
                                        const std::function<void(const SofteningStep&)>& onStep = {},
                                        const LoopHooks& hooks = {});

}  // namespace demix
