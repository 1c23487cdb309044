#pragma once
// A run driven by user-defined zones ([[loading.zone]]) for a given time:
// the general loading of `demix run` when no built-in test fits.
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "demix/analysis/fragments.hpp"
#include "demix/fem/fe_spec.hpp"
#include "demix/loading/settle.hpp"
#include "demix/loading/zones.hpp"
#include "demix/solver/time_loop.hpp"

namespace demix {

struct ZoneRunResult {
  std::vector<std::string> zoneNames;
  std::vector<std::size_t> zoneSizes;   ///< DEs per zone
  std::vector<Vec3> reactions;          ///< final force of each zone on the sample [N]
  std::vector<double> peakReactions;    ///< largest |force| of each zone over the run [N]
  /// |mean force| of each zone over the last tenth of the samples: what is
  /// left once the free ringing of the pieces averages out [N]
  std::vector<double> meanReactionsAtEnd;
  std::vector<Vec3> travels;            ///< final travel of each zone's force-driven components [m]
  std::vector<Platen> platens;          ///< with their final and peak reactions
  Energies energies;                    ///< at the end
  double timeStep = 0, criticalTimeStep = 0;
  double leastCriticalTimeStep = 0;  ///< of the rechecks in the run (infinite: none)
  long steps = 0;                       ///< steps run
  bool stoppedAfterPeak = false;        ///< ended early by stopAfterPeak
  double settledAt = -1;                ///< [s]: when the settle test ended the run; -1: it did not
  std::size_t particles = 0, links = 0;
  std::size_t brokenLinks = 0;
  std::size_t brokenInShear = 0;  ///< of them, by the shear criterion
  FragmentTables fragments;                   ///< at the end (empty without fracture)
  std::string timeStepLimit;          ///< what set the step
  struct Drive {
    std::string name;
    Vec3 reaction{Vec3::Zero()};
    double peakForce = 0;
  };
  std::vector<Drive> drives;                  ///< FE drives
  std::size_t feNodes = 0, feElements = 0, feContacts = 0;  ///< contacts acting at the end
  std::size_t bondLinks = 0;                  ///< steel-concrete links
};

/// What a zone run loads the sample with.
struct ZoneLoading {
  std::vector<ZoneSpec> zones;
  std::vector<Platen> platens;
  FemSection fem;                ///< FE parts in contact with the DEs (may be empty)
  double feFrictionAngle = 0;    ///< DE-FE Coulomb angle [rad]
  Vec3 gravity{Vec3::Zero()};    ///< [m/s^2]
  double duration = 0;           ///< [s]
  /// End early, as a press stops at failure: once the force of `stopForce` (an FE drive, zone or platen)
  /// has stayed below `stopAfterPeak` times its largest sampled value for a fiftieth of the run. 0: never.
  /// The stop acts only once that force has exceeded `stopAbove`: a contact that lets go before the
  /// sample is loaded (a strip bouncing on a few DEs) is not a failure.
  std::string stopForce;
  double stopAfterPeak = 0;
  double stopAbove = 0;  ///< [N]
  SettleSpec settle;     ///< end once these FE probes have stopped moving
};

/// A zone run's Model, built and with its time step decided, and what its
/// run needs besides.
struct ZoneModel {
  Model model;
  ZoneRunResult result;      ///< what is known before the run: sizes, time step, steps to run
  double initialEnergy = 0;  ///< kinetic + elastic at t = 0 (moving FE parts)
  ZoneLoading loading;
  DemControls controls;
  nlohmann::json setup;      ///< mesh and padding figures, when built from a scenario
};

/// `mesh` (may be null) resolves zones given by physical group. `note`
/// gets the time step line.
ZoneModel buildZoneModel(const Assembly& sample, const MicroMacroParams& material, const ZoneLoading& loading,
                         const DemControls& controls, const TetMesh* mesh,
                         const std::function<void(const std::string&)>& note = {});
/// A zone run's loop over its ZoneModel (which outlives it): stepped by
/// runZoneModel in one go, or a block at a time (the run object, Python),
/// with the same bits. Stops at loading.duration, after the peak, or once
/// settled.
class ZoneRun {
 public:
  ZoneRun(ZoneModel& z, LoopHooks hooks);
  ~ZoneRun();
  ZoneRun(const ZoneRun&) = delete;
  ZoneRun& operator=(const ZoneRun&) = delete;
  /// Up to `n` more steps; the steps taken.
  long advance(long n);
  bool done() const;
  long totalSteps() const;
  const ThreadTuner& threads() const;  ///< the loop's threads (chosen in the loop, or as given)
  /// Where the loop stands: a restart restores them before the first advance().
  RunCounters& counters() { return counters_; }
  /// The final checkpoint (with hooks.checkpoint) and the run's figures.
  ZoneRunResult finish();

 private:
  ZoneModel& z_;
  LoopHooks hooks_;
  ZoneRunResult r_;
  RunCounters counters_;
  std::vector<TrailingMean<Vec3>> recent_;  // the zones' forces over the last tenth of the samples
  std::unique_ptr<TimeLoop> loop_;
};

/// Run it for loading.duration (or until the stop after peak).
ZoneRunResult runZoneModel(ZoneModel& z, const LoopHooks& hooks);
/// Both.
ZoneRunResult runZones(const Assembly& sample, const MicroMacroParams& material, const ZoneLoading& loading,
                       const DemControls& controls, const TetMesh* mesh, const LoopHooks& hooks);

}  // namespace demix
