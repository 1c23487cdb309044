// demix run: the scenario's run (run/run.hpp) to its end, with its lines on stderr.
#include <fmt/core.h>

#include "commands.hpp"
#include "common.hpp"
#include "demix/core/error.hpp"
#include "demix/core/interrupt.hpp"
#include "demix/parallel/communicator.hpp"
#include "demix/run/run.hpp"

namespace demix::cli {

int run(const CommonArgs& args) {
  const Scenario s = scenarioOf(args);
  RunOptions o;
  o.output = args.output;
  o.overrides = args.overrides;
  o.maxMemoryGiB = args.maxMemoryGiB;
  o.checkpointEvery = args.checkpointEvery;
  o.restart = args.restart;
  o.note = printNote;
  const Communicator& world = Communicator::world();
  if (world.several()) {
    if (!args.checkpointEvery.empty() || !args.restart.empty())
      throw InputError("--checkpoint-every and --restart run on one process only for now (without mpirun)");
    o.write = world.rank() == 0;  // the others compute the same and write nothing
    if (!o.write) o.note = nullptr, o.progress = false;
  }
  Run run(s, std::move(o));
  try {
    run.advance();
  } catch (const UnstableRun& e) {  // found alike on every process
    if (world.rank() != 0) return 4;
    fmt::print(stderr, "demix: error: {}\n", e.what());
    if (!e.folder().empty()) fmt::print(stderr, "demix: output up to the last good step in {}/\n", e.folder().string());
    return 4;
  } catch (const Interrupted& e) {
    if (!run.checkpoints()) throw;
    fmt::print(stderr, "\ndemix: {}; the state is saved in {}\ndemix: go on with: {}\n", e.what(),
               run.checkpointFile().string(), run.restartCommand());
    return 128 + e.signal();
  }
  run.finish();
  return 0;
}

}  // namespace demix::cli
