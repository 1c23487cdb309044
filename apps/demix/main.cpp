// demix: the command line.
//
//   demix pack SCENARIO.toml [-o DIR] [--set key=value]...
//       mesh (or read) the structure, pad it with spheres, write the
//       assembly, its ParaView files, metrics (summary.json) and plots.
//   demix run SCENARIO.toml [-o DIR] [--set key=value]... [--checkpoint-every T] [--restart FILE]
//       a virtual lab test ([loading] test) or a zone run (zones, platens,
//       FE parts, impacts): time series, ParaView series, summary.json,
//       plots; zone runs save checkpoints and go on from them.
//   demix calibrate SCENARIO.toml [-o DIR] [--set key=value]...
//       identify alpha, beta, gamma of Eq. (1) for the scenario's E and nu,
//       then, where [calibration] asks, T, xi, C0 or the bond's lambda_a;
//       writes calibration.toml for material.calibration of later runs.
//   demix metrics ASSEMBLY.dea [--mesh FILE.msh] [--range F]
//       packing metrics of a saved assembly, as JSON on stdout.
#include <CLI/CLI.hpp>
#include <fmt/core.h>

#include <cstdlib>
#include <new>
#include <string>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "commands.hpp"
#include "demix/core/error.hpp"
#include "demix/core/interrupt.hpp"
#include "demix/core/progress.hpp"
#include "demix/core/stage.hpp"
#include "demix/core/thread_tuner.hpp"
#include "demix/io/scenario.hpp"
#include "demix/parallel/communicator.hpp"

namespace {

int demixMain(int argc, char** argv) {
  using namespace demix;
  const Communicator& world = Communicator::world();
  // Spread over processes: input errors and signals come alike to every one
  // and the first says them; any other error ends the whole job, said by
  // the process that met it.
  const bool root = world.rank() == 0;
  const std::string who = world.several() ? fmt::format("process {} of {}: ", world.rank(), world.size()) : "";
  auto failed = [&](int code) {
    if (world.several()) world.abort(code);
    return code;
  };
  CLI::App app{"demix: DEM/FEM simulation of damage in reinforced concrete"};
  app.set_version_flag("--version", std::string("demix ") + DEMIX_VERSION);
  app.require_subcommand(1);
  bool progress = false, quiet = false;
  int threads = 0;
  cli::CommonArgs args;
  // Global flags: accepted before or after the subcommand (fallthrough).
  app.add_flag("--progress", progress, "Show progress lines even when stderr is not a terminal");
  app.add_flag("--quiet", quiet, "Never show progress lines");
  app.add_option("--threads", threads, "OpenMP threads (default: OMP_NUM_THREADS, else every core)")
      ->check(CLI::Range(1, 1024));
  app.add_option("--max-memory", args.maxMemoryGiB,
                 "Refuse meshing and padding estimated to need more than this [GiB] (default 8)")
      ->check(CLI::Range(0.01, 1e6));

  auto scenarioCommand = [&](const char* name, const char* help) {
    auto* c = app.add_subcommand(name, help);
    c->fallthrough();
    c->add_option("scenario", args.scenario, "Scenario file (TOML)")->required();
    c->add_option("-o,--output", args.output, "Output directory (default: [output] directory)");
    c->add_option("--set", args.overrides, "Override a scenario key: --set geometry.tets_per_edge=5");
    return c;
  };
  auto* pack = scenarioCommand("pack", "Mesh and pad a structure with spheres; write assembly, VTK, metrics, plots");
  auto* run = scenarioCommand("run", "Run the scenario: its virtual lab test (compression, tension, shear) or its "
                                     "zone run (zones, platens, FE parts, impacts)");
  run->add_option("--checkpoint-every", args.checkpointEvery,
                  "Save the whole state every T seconds of simulated time, or every N steps with 'Nsteps' "
                  "(zone runs); SIGINT/SIGTERM also save it");
  run->add_option("--restart", args.restart,
                  "Go on from a checkpoint.h5: in the staging folder of a run that stopped (the same scenario and "
                  "--set options), or in a finished result, into a new folder given with -o (loading.duration, the "
                  "[output] keys and --checkpoint-every may change)");
  auto* calibrate = scenarioCommand("calibrate", "Identify alpha, beta, gamma for the scenario's E and nu, then what "
                                                 "[calibration] asks: T, xi, C0, or the bond's lambda_a");

  std::string keysSection;
  auto* keys = app.add_subcommand("keys", "List the scenario keys, as demix declares them "
                                          "([damping], ...), with units, defaults and ranges (Markdown)");
  keys->add_option("section", keysSection, "Only this section's keys, and those of the sections under it (\"top\": the keys outside any section)");
  bool keysAlone = false;
  keys->add_flag("--alone", keysAlone, "Not the sections under it (one table, as docs/scenario.md has it)");

  std::string assembly, meshFile;
  double range = 1.2;
  auto* metrics = app.add_subcommand("metrics", "Packing metrics of a saved assembly (JSON on stdout)");
  metrics->fallthrough();
  metrics->add_option("assembly", assembly, "Assembly file (.dea)")->required();
  metrics->add_option("--mesh", meshFile, "Gmsh mesh of the domain (for volume and solid fraction)");
  metrics->add_option("--range", range, "Interaction-range factor on R_I + R_J")->check(CLI::Range(1.0, 3.0));

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    fmt::print(stderr, "demix: error: {}\nRun 'demix --help' or 'demix COMMAND --help' for the usage.\n", e.what());
    return 2;  // every usage error
  }
  Progress::setMode(quiet || !root ? 0 : progress ? 1 : -1);
#ifdef _OPENMP
  if (threads > 0) omp_set_num_threads(threads);
#endif
  // Threads nobody chose: every core, or one where that runs faster (a
  // shared machine, a small model); core/thread_tuner.hpp.
  chooseThreadsInLoop(threads == 0 && !std::getenv("OMP_NUM_THREADS"));
  installInterruptHandlers();
  try {
    if (*pack) return cli::pack(args);
    if (*run) return cli::run(args);
    if (*calibrate) return cli::calibrate(args);
    if (*metrics) return cli::metrics(assembly, meshFile, range);
    if (*keys) {
      fmt::print("{}", declaredKeysTable(keysSection, keysAlone));
      return 0;
    }
  } catch (const Interrupted& e) {
    // Unwinding removed the staging folder; an earlier result is as it was.
    // Spread over processes, mpirun gave every one the signal: each stops
    // (in the time loop, all at the same step), and the first says it.
    if (root) fmt::print(stderr, "\ndemix: {}; stopped, no results written\n", e.what());
    return 128 + e.signal();
  } catch (const InputError& e) {
    // The others leave quietly: the launcher ends the job when the first
    // has said why and exits, not before (its message would be lost).
    if (!root) return 0;
    fmt::print(stderr, "demix: error: {}\n", e.what());
    return 2;
  } catch (const FileError& e) {  // a full disk, an I/O error: the message says what is kept, and how to go on
    std::string lines = e.what();
    for (std::size_t at = lines.find('\n'); at != std::string::npos; at = lines.find('\n', at + 1))
      lines.replace(at, 1, "\ndemix: ");
    fmt::print(stderr, "demix: error: {}{}\n", who, lines);
    return failed(5);
  } catch (const std::bad_alloc&) {
    fmt::print(stderr, "demix: error: {}{}\n", who, outOfMemoryMessage());
    return failed(6);
  } catch (const std::exception& e) {
    fmt::print(stderr, "demix: internal error: {}{}\n", who, e.what());
    return failed(3);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  demix::startProcesses(argc, argv);
  const int code = demixMain(argc, argv);
  demix::stopProcesses();
  return code;
}
