#pragma once
// From a scenario to what the drivers and the Model take: the DE assembly
// (read, or meshed and padded under the size guard), the material, the
// controls, the loading; and buildModel, the whole set-up of a zone run.
// The command line and the Python module both start here.
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "demix/io/scenario.hpp"
#include "demix/mesh/tet_mesh.hpp"
#include "demix/packing/assembly.hpp"
#include "demix/solver/lab_test.hpp"
#include "demix/solver/zone_run.hpp"

namespace demix {

/// A line for the user (meshing, padding, warnings); may be empty.
using Note = std::function<void(const std::string&)>;

/// The scenario's assembly: packing.assembly if given, else mesh + pad.
/// Fills `info` with what was done (mesh, padding, timings). Before meshing
/// and before padding, the job's size is estimated and refused past
/// `maxMemoryGiB` (packing/size_guard.hpp). `packed` (a restart's spheres,
/// from its checkpoint): the mesh is made, for its groups and volume, but
/// not padded again, since Gmsh may number a shape's corners otherwise in a
/// process that did other work first, and the padding follows the numbering.
Assembly obtainAssembly(const Scenario& s, double maxMemoryGiB, TetMesh& mesh, nlohmann::json& info,
                        const Note& note = {}, const Assembly* packed = nullptr);

/// E, nu, alpha, beta, gamma; InputError naming the first missing key.
MicroMacroParams materialParams(const Scenario& s);
/// Density, interaction range, time step; InputError naming missing keys.
DemControls demControls(const Scenario& s);
/// The virtual test of [loading]; InputError if loading.test is missing.
LabTestSpec labTestSpec(const Scenario& s);
/// The zones, platens, FE parts, gravity and duration of a zones run.
ZoneLoading zoneLoading(const Scenario& s, const DemControls& controls);

/// The Model of a zone-run scenario (loading.test = "zones"), built as
/// `demix run` builds it, with its time step decided; `mesh` and `info` as
/// obtainAssembly fills them.
ZoneModel buildModel(const Scenario& s, double maxMemoryGiB = 8, const Note& note = {});

}  // namespace demix
