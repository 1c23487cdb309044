#pragma once
// Children (the plot scripts) start from an argument vector through
// posix_spawnp: no shell ever sees a path, so no quote or space in it can
// run anything.
#include <string>
#include <vector>

namespace demix {

/// Run argv[0] (searched in PATH when it has no '/') with `argv`, wait for
/// it, and return its exit status; 127 if it could not start, 128 + n if
/// signal n ended it.
int runChild(const std::vector<std::string>& argv);

}  // namespace demix
