#pragma once
// The PNG figures of a result folder are drawn by the scripts in scripts/,
// run with Debian's python3 in a child process (no shell).
#include <string>

namespace demix {

/// Run scripts/<script> DIR with /usr/bin/python3 (DEMIX_PYTHON overrides;
/// DEMIX_SCRIPTS_DIR moves scripts/). A failure is not an error: the results
/// stand without the figure, and the returned line (empty on success) says why.
std::string runPlotScript(const std::string& script, const std::string& dir);

}  // namespace demix
