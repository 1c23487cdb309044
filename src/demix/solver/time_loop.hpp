#pragma once
// Advancing a DemSolver over many steps with what every run needs: samples
// for time series, ParaView frames, progress, and the instability check.
#include <functional>
#include <string>
#include <optional>

#include "demix/dem/time_step.hpp"
#include "demix/packing/assembly.hpp"
#include "demix/solver/dem_solver.hpp"

namespace demix {

/// Controls shared by every DEM run.
struct DemControls {
  double density = 2400;           ///< [kg/m^3]
  double interactionRange = 1.2;   ///< link creation factor [-]
  double timeStep = 0;             ///< [s]; 0: safety x critical
  double timeStepSafety = 0.5;     ///< [-]
  int samples = 200;               ///< time-series rows over the run
  int frames = 0;                  ///< ParaView frames over the run (0: none)
  std::optional<ConcreteParams> fracture;  ///< concrete law; elastic links without it
  double contactFrictionAngle = 0;         ///< Phi_c [rad], with fracture
  StrainRateLaw strainRate;                ///< with fracture; off by default
};

/// Spheres at rest, their links, and the time step to use.
struct DemSetup {
  Particles particles;
  CohesiveLinks links;
  TimeStepEstimate critical;
  double timeStep;
  std::optional<ContactParams> contacts;  ///< to enable on the solver (with fracture)
};
/// Throws InputError for bad material or controls.
DemSetup prepareDem(const Assembly& sample, const MicroMacroParams& material, const DemControls& controls);

struct LoopHooks {
  std::function<void(const DemSolver&, const Energies&)> sample;  ///< `samples` times, last at the end
  std::function<void(const DemSolver&, int frame)> frame;         ///< `frames` times, last at the end
  std::function<void(long step, long total)> progress;
  std::function<bool()> stop;  ///< asked after every sample: true ends the run early
  std::function<void(const std::string&)> note;  ///< a line for the user before the run (the time step, say)
};

/// Run `steps` steps (fewer if `hooks.stop` says so); returns the steps run. Every 1000 steps and at every sample the energies are
/// checked: a NaN, or more kinetic + elastic energy than twice the work of
/// the zones (plus `initialEnergy`), throws std::runtime_error naming the
/// step, the time and the DE with the largest velocity.
long runSteps(DemSolver& solver, long steps, int samples, int frames, const LoopHooks& hooks,
              double initialEnergy = 0);

}  // namespace demix
