// demix calibrate: the scenario's calibration (run/calibration_run.hpp), its lines on stderr.
#include "commands.hpp"
#include "common.hpp"
#include "demix/run/calibration_run.hpp"

namespace demix::cli {

int calibrate(const CommonArgs& args) {
  const Scenario s = scenarioOf(args);
  CalibrationOptions o;
  o.output = args.output;
  o.maxMemoryGiB = args.maxMemoryGiB;
  o.note = printNote;
  runCalibration(s, o);
  return 0;
}

}  // namespace demix::cli
