#pragma once
// Scenario files (TOML): SI units; sections [geometry], [packing],
// [material], [loading], [output]. Every key is documented in
// docs/scenario.md. Unknown keys, wrong types and out-of-range values throw
// InputError naming the file, the line and the key.
#include <optional>
#include <string>
#include <vector>

#include "demix/dem/link_law.hpp"
#include "demix/dem/laws/compaction.hpp"
#include "demix/dem/laws/rolling.hpp"
#include "demix/dem/laws/strain_rate.hpp"
#include "demix/fem/fe_spec.hpp"
#include "demix/loading/platen.hpp"
#include "demix/loading/settle.hpp"
#include "demix/loading/zones.hpp"
#include "demix/mesh/gmsh_mesher.hpp"
#include "demix/packing/sphere_padder.hpp"
#include "demix/core/scenario_key.hpp"

namespace demix {

struct GeometrySection {
  std::string shape = "box";       ///< box | cylinder | notched_plate | beam | mesh_file
  ShapeSpec spec;                  ///< built-in shape dimensions [m]
  double elementSize = 0;          ///< target tet edge [m] (0: from tets_per_edge)
  int tetsPerEdge = 0;             ///< tets along the shape's reference length
  std::string meshFile;            ///< for shape = "mesh_file", resolved against the scenario's folder
  /// The geometry is read from `meshFile`, not meshed from a built-in shape.
  bool fromMeshFile() const { return shape == "mesh_file"; }
};

struct MaterialSection {
  std::optional<double> density;       ///< [kg/m^3]
  std::optional<double> youngModulus;  ///< [Pa]
  std::optional<double> poissonRatio;  ///< [-]
  std::optional<double> alpha, beta, gamma;  ///< packing parameters of Eq. (1) [-]
  std::string calibration;             ///< file with alpha, beta, gamma (from `demix calibrate`)
  /// The link law, given by its name in dem/link_laws.cpp (material.law:
  /// "elastic", "concrete", "brittle"); not given: concrete with its keys.
  LinkLaw law = LinkLaw::Elastic;
  // Fracture (seed Eqs. (2)-(5)): all five or none; the brittle law takes
  // tensile_strength, cohesion and contact_friction_angle.
  std::optional<double> tensileStrength;       ///< T [Pa]
  std::optional<double> cohesion;              ///< C0 [Pa]
  std::optional<double> frictionAngle;         ///< Phi_i [rad] (given in degrees)
  std::optional<double> contactFrictionAngle;  ///< Phi_c [rad] (given in degrees)
  std::optional<double> softening;             ///< xi [-]
  StrainRateLaw strainRate;                    ///< strain_rate_*: off unless all four are given
  RollingParams rolling;                       ///< rolling_stiffness, rolling_friction: off unless both are given
  CompactionLaw compaction;                    ///< compaction_stress, _slope, _strain: off unless all three are given
  double contactRestitution = 1;               ///< e of the contacts' normal dashpot [-]; 1: none
};

struct DemSection {
  double timeStep = 0;          ///< [s]; 0: automatic
  double timeStepSafety = 0.5;  ///< fraction of the critical step [-]
  bool spectralStep = false;  ///< the DEs' critical step from their springs' spectrum, not a bound per DE
  double rebalanceAbove = 1.2;  ///< spread over processes: the work imbalance that re-spreads the model [-]
};

/// [loading] test: one of the virtual lab tests on the sample, or the user's
/// own zones, platens and FE drives.
enum class LoadingTest { None, Compression, Tension, Shear, Zones };
/// Its name in scenario files and summary.json ("" for None).
const char* loadingTestName(LoadingTest t);

/// Every scenario key demix knows, as its sections (io/scenario/*.cpp) and
/// the force contributors (model/forces/) declare them, in that order.
std::vector<const ScenarioKey*> scenarioKeys();
/// The keys of `section` and of the sections under it ("loading": also
/// [[loading.zone]], [loading.settle]...; "top": the keys outside any
/// section; "": all), one Markdown table per section: what `demix keys`
/// prints and docs/scenario.md carries between its markers (`alone`: that
/// section's table only, as each marker holds one). Throws InputError for
/// a section without keys.
std::string declaredKeysTable(const std::string& section = "", bool alone = false);

struct LoadingSection {
  LoadingTest test = LoadingTest::None;
  int axis = 2;                 ///< loading axis (shear: normal of the sheared faces)
  int shearDirection = 0;       ///< shear: direction of sliding
  double strain = 1e-4;         ///< magnitude of the imposed strain [-]
  double duration = 0;          ///< ramp [s]; 0: from `transits`
  double transits = 20;         ///< ramp as P-wave transits over the sample [-]
  double hold = 0;              ///< extra time after the ramp, fraction of it [-]
  double zoneThickness = 0;     ///< loaded slabs [m]; 0: 2 Rmax
  std::vector<ZoneSpec> zones;  ///< [[loading.zone]], for test = "zones"
  std::vector<Platen> platens;  ///< [[loading.platen]], for test = "zones"
  Vec3 gravity{Vec3::Zero()};   ///< on DEs and FE parts [m/s^2]
  std::string stopForce;        ///< test = "zones": the FE drive, zone or platen watched by stop_after_peak
  double stopAfterPeak = 0;     ///< end once its force fell below this fraction of its peak (0: never) [-]
  double stopAbove = 0;         ///< ... once that force has exceeded this [N]
  SettleSpec settle;            ///< [loading.settle]: end once the FE probes it names have stopped moving
};

struct CalibrationSection {
  double tolerance = 0.005;     ///< relative, on E and nu [-]
  int maxIterations = 12;
  double compressiveStrength = 0;  ///< target sigma_c for C0 [Pa]; 0: no strength stage
  double strengthTolerance = 0.02; ///< relative, on sigma_c [-]
  double strengthStrain = 5e-3;    ///< compression driven to this strain at most [-]
  double strengthTransits = 60;    ///< its ramp, in P-wave transits [-]
  double fractureEnergy = 0;       ///< target G_f for xi [J/m^2]; 0: no softening stage
  double fractureTolerance = 0.05; ///< relative, on G_f [-]
  double fractureStrain = 1e-3;    ///< the tension test to separation goes to this strain [-]
  double fractureTransits = 200;   ///< its ramp, in P-wave transits [-]
  double tensileStrength = 0;      ///< target splitting strength for T (Brazilian test, a zones run) [Pa]; 0: none
  double tensileTolerance = 0.03;  ///< relative, on sigma_t (splitting or direct) [-]
  double directTensileStrength = 0;  ///< target peak of a direct tension test for T (a uniaxial scenario) [Pa]; 0: none
  std::string press;               ///< the FE drive or platen whose peak force is P
  double crackArea = 0;            ///< a zones run: xi on a notched sample, G_f over this ligament [m^2]
  std::string pull;                ///< ... and the zone that pulls it apart
  // The pull-out stage: lambda_a (and the slip stiffness) of a bond law.
  std::vector<double> interactionFactors;  ///< candidates; non-empty: the stage runs
  std::vector<double> slipStiffnesses;     ///< candidates [Pa/m]; empty: the law's own
  std::string pullDrive;                   ///< the FE drive that pulls the bar
  std::string freeEnd;                     ///< the FE probe at its free end
  double bondedLength = 0;                 ///< l_b [m]
};

/// [[output.probe]]: the mean displacement of the DEs whose initial centre
/// lies in a box, as series.csv columns <name>_ux, _uy, _uz (zone runs).
struct DeProbeSpec {
  std::string name;
  Box3 within;
};

struct OutputSection {
  std::vector<DeProbeSpec> probes;
  std::string directory = "demix-out";  ///< results folder (relative: to the scenario file's folder)
  bool vtk = true;                      ///< spheres.vtu, mesh.vtu; series of frames for runs
  bool plots = true;                    ///< PNG plots through matplotlib
  int frames = 10;                      ///< ParaView frames over a run
  int samples = 200;                    ///< rows of the time series over a run
};

struct Scenario {
  std::string path;  ///< the file it came from
  std::string title;
  GeometrySection geometry;
  PaddingParams packing;
  std::string assemblyFile;       ///< packing.assembly: use this assembly instead of padding
  /// packing.accept_thin_members: why members thinner than the converged
  /// resolution are meant (summary.json keeps it); "" warns about them.
  std::string thinMembersAccepted;
  double interactionRange = 1.2;  ///< links join pairs closer than this x (R_I + R_J) [-]
  MaterialSection material;
  DemSection dem;
  LoadingSection loading;
  FemSection fem;                 ///< [fem]: steel and other FE parts, for test = "zones"
  CalibrationSection calibration;
  OutputSection output;
  /// The keys the force contributors declare (damping.*), each with its
  /// value: the scenario's, else its default.
  ContributorKeys contributorKeys;
  std::vector<std::string> warnings;  ///< what is valid but likely not meant (a platen moving away, ...)
};

/// Whether `text` is one TOML value (3e6, "text", [1, 2], true, {a = 1}).
bool isTomlValue(const std::string& text);
/// `text` as a TOML basic string, quoted and escaped.
std::string tomlString(const std::string& text);

/// Where overrides come from: errors name them as the user wrote them.
enum class OverrideStyle { CommandLine, Python };

/// The first key (dotted, "material.cohesion") whose value differs between
/// two scenarios, each a file's text with its overrides applied, leaving out
/// the keys in `mayChange` and the sections under them ("output": all of
/// [output]); "" when none does.
std::string changedScenarioKey(const std::string& textA, const std::vector<std::string>& overridesA,
                               const std::string& textB, const std::vector<std::string>& overridesB,
                               const std::vector<std::string>& mayChange);

/// Parse and validate. `overrides` are "dotted.key=toml-value" strings
/// (from --set, or a Python dict) applied over the file before validation.
Scenario loadScenario(const std::string& path, const std::vector<std::string>& overrides = {},
                      OverrideStyle style = OverrideStyle::CommandLine);

/// The element size a scenario asks for, given the padding radii (if set).
double targetElementSize(const Scenario& s);

/// What a calibration's alpha, beta, gamma belong to: the interaction range
/// and the padding's Rmax / Rmin (0: not known before padding, an assembly file).
struct CalibrationPacking {
  double interactionRange = 1.2;
  double radiusRatio = 0;
};
/// The packing a calibration file records (io/calibration_file.hpp).
CalibrationPacking calibrationPacking(const Scenario& s);

/// Read alpha, beta, gamma (and identified strengths) from a calibration file
/// written by `demix calibrate`. InputError if its [packing] table records an
/// interaction range or radius ratio other than `packing`'s: its parameters
/// do not transfer. A file without that table (older, or written by hand) is read.
/// An identified strength replaces the scenario's; where they differ, a line
/// saying so is added to `warnings` (when given).
void readCalibration(const std::string& path, MaterialSection& into, const CalibrationPacking& packing = {},
                     std::vector<std::string>* warnings = nullptr);
/// Read lambda_a and the slip stiffness (and the bar diameter they belong
/// to) from the [bond] table of a pull-out calibration file; InputError as
/// for readCalibration.
void readBondCalibration(const std::string& path, FeBondSpec& into, const CalibrationPacking& packing = {});

}  // namespace demix
