#pragma once
// What the commands share: from a scenario to an assembly, a material, a test.
#include <nlohmann/json.hpp>
#include <string>

#include "demix/io/scenario.hpp"
#include "demix/mesh/tet_mesh.hpp"
#include "demix/packing/assembly.hpp"
#include "demix/solver/lab_test.hpp"
#include "demix/solver/scenario_setup.hpp"
#include "demix/solver/zone_run.hpp"
#include "commands.hpp"

namespace demix::cli {

/// The scenario with its --set overrides; its warnings printed.
Scenario scenarioOf(const CommonArgs& args);

/// -o if given (relative to the working directory), else output.directory
/// (relative to the scenario file, like every path in it).
std::string outputDirectory(const Scenario& s, const CommonArgs& args);

/// The scenario's assembly (solver/scenario_setup.hpp), its lines printed,
/// under --max-memory.
Assembly obtainAssembly(const Scenario& s, const CommonArgs& args, TetMesh& mesh, nlohmann::json& info);
/// "demix: LINE" on stderr, for each line of the text.
void printNote(const std::string& line);

}  // namespace demix::cli
