#pragma once
// Advancing a Model over many steps with what every run needs: samples
// for time series, ParaView frames, progress, and the instability check.
#include <algorithm>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "demix/core/thread_tuner.hpp"
#include "demix/dem/time_step.hpp"
#include "demix/packing/assembly.hpp"
#include "demix/model/model.hpp"

namespace demix {

/// Mean of the last `window` values added (a ring, filled once): the load
/// left at the end of a run, once the free ringing of its pieces, which
/// nothing damps, averages out.
template <class T>
class TrailingMean {
 public:
  TrailingMean(std::size_t window, const T& zero) : window_(std::max<std::size_t>(1, window)), zero_(zero) {}
  void add(const T& v) {
    if (values_.size() < window_) values_.push_back(v);
    else values_[added_ % window_] = v;
    ++added_;
  }
  T mean() const {
    T sum = zero_;
    for (const T& v : values_) sum += v;
    return values_.empty() ? zero_ : T(sum / double(values_.size()));
  }

 private:
  std::size_t window_, added_ = 0;
  T zero_;
  std::vector<T> values_;
};

/// Controls shared by every DEM run.
struct DemControls {
  double density = 2400;           ///< [kg/m^3]
  double interactionRange = 1.2;   ///< link creation factor [-]
  double timeStep = 0;             ///< [s]; 0: safety x critical
  double timeStepSafety = 0.5;     ///< [-]
  TimeStepBound timeStepBound = TimeStepBound::Gershgorin;
  double rebalanceAbove = 1.2;     ///< spread over processes: the work imbalance that re-spreads the model [-]
  int samples = 200;               ///< time-series rows over the run
  int frames = 0;                  ///< ParaView frames over the run (0: none)
  std::optional<ConcreteParams> fracture;  ///< strengths of a law that breaks links; elastic links without it
  LinkLaw law = LinkLaw::Concrete;         ///< with fracture: concrete or brittle
  double contactFrictionAngle = 0;         ///< Phi_c [rad], with fracture
  StrainRateLaw strainRate;                ///< with fracture; off by default
  RollingParams rolling;                   ///< of broken links and contacts; off by default
  double contactRestitution = 1;           ///< of their normal dashpot (dem/laws/contact_damping.hpp); 1: none
  ContributorKeys contributorKeys;         ///< the keys force contributors declare (damping.*)
};

/// Spheres at rest and their links; the Model decides the time step once
/// everything is in it (Model::decideTimeStep).
struct DemSetup {
  Particles particles;
  CohesiveLinks links;
  std::optional<ContactParams> contacts;  ///< to enable on the model (with fracture)
};
/// Throws InputError for bad material or controls.
DemSetup prepareDem(const Assembly& sample, const MicroMacroParams& material, const DemControls& controls);

/// Where a run stands, beyond the Model: what a checkpoint needs to go on
/// as if the run had never stopped.
struct RunCounters {
  long step = 0;        ///< steps run
  int frame = 0;        ///< ParaView frames written
  double stopPeak = 0;  ///< stop after peak: the largest sampled force so far [N]
  int stopBelow = 0;    ///< samples in a row below the stop threshold
  std::vector<double> settleHistory;  ///< the samples the settle window holds (loading/settle.hpp)
  void archive(StateArchive& a) {
    a.value("step", step);
    a.value("frame", frame);
    a.value("stop_peak", stopPeak);
    a.value("stop_below", stopBelow);
    a.array("settle_history", settleHistory);
  }
};

struct LoopHooks {
  std::function<void(const Model&, const Energies&)> sample;  ///< `samples` times, last at the end
  std::function<void(const Model&, int frame)> frame;         ///< `frames` times, last at the end
  std::function<void(long step, long total, double time)> progress;  ///< time: simulated [s]
  std::function<bool()> stop;  ///< asked after every sample: true ends the run early
  std::function<void(const std::string&)> note;  ///< a line for the user before the run (the time step, say)
  /// Save the state, every `checkpointEvery` steps, and when a signal ends the run.
  std::function<void(Model&, const RunCounters&)> checkpoint;
  long checkpointEvery = 0;        ///< [steps]; 0: see checkpointEveryTime
  double checkpointEveryTime = 0;  ///< [s of simulated time]; 0 and checkpointEvery 0: no periodic checkpoints
  /// Called once the model is built, before the first step: a restart
  /// restores the model and the counters here.
  std::function<void(Model&, RunCounters&)> restore;
  /// Spread over processes: what `sample` reads, made current before it;
  /// unset, every DE and bond link is.
  std::optional<StateNeeded> sampleReads;
  /// Estimate the DEs' critical step again (its spectral estimate) about
  /// ten times over the run, as links break and contacts form: a step that
  /// it no longer allows stops the run with a message (on one process).
  bool recheckStep = false;
};

/// A run's steps, taken in as many calls as the caller likes with the same
/// bits as in one: samples every steps/samples steps and at the end, frames
/// (the first at t = 0) every steps/frames steps and at the end, progress,
/// periodic checkpoints, and the stop test after each sample. Every 1000
/// steps and at every sample the energies are checked: a NaN, or more
/// kinetic + elastic energy than twice the work of the zones (plus
/// `initialEnergy`), throws std::runtime_error naming the step, the time and
/// the DE with the largest velocity.
class TimeLoop {
 public:
  /// `counters` (may be null: the loop keeps its own) outlive the loop; a
  /// restart restores them before the first advance().
  TimeLoop(Model& solver, long steps, int samples, int frames, LoopHooks hooks, double initialEnergy = 0,
           RunCounters* counters = nullptr);
  /// Take up to `n` more steps, fewer at the end or when the stop test says
  /// so; returns the steps taken.
  long advance(long n);
  /// All of them.
  long finish() { return advance(total_); }
  bool done() const { return stopped_ || counters().step >= total_; }
  long total() const { return total_; }
  /// Steps taken so far (with those before a restart).
  long step() const { return counters().step; }
  const RunCounters& counters() const { return counters_ ? *counters_ : own_; }
  RunCounters& counters() { return counters_ ? *counters_ : own_; }
  const LoopHooks& hooks() const { return hooks_; }
  const ThreadTuner& threads() const { return threads_; }
  /// The smallest critical step of the rechecks so far (infinite: none).
  double leastCriticalStep() const { return leastCritical_; }

 private:
  int agreedInterrupt(long step);
  void recheckStep(long step);
  long recheckEvery_ = 0;
  double leastCritical_ = std::numeric_limits<double>::infinity();
  long nextAgreement_ = 0, lastAgreement_ = 0;  // spread over processes: when they compare signals
  double sinceAgreement_ = 0;  // [s] of steps since the last comparison, on this process
  Model& solver_;
  ThreadTuner threads_{threadsChosenInLoop()};
  long total_, sampleEvery_, frameEvery_, checkpointEvery_;
  LoopHooks hooks_;
  double initialEnergy_;
  RunCounters own_;
  RunCounters* counters_;
  bool stopped_ = false;
};

/// Run `steps` steps (fewer if `hooks.stop` says so) in one TimeLoop;
/// returns the steps run.
long runSteps(Model& solver, long steps, int samples, int frames, const LoopHooks& hooks,
              double initialEnergy = 0, RunCounters* counters = nullptr);

}  // namespace demix
