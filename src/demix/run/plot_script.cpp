#include "demix/run/plot_script.hpp"

#include <fmt/format.h>

#include <cstdlib>
#include <filesystem>
#include <vector>

#include "demix/core/child_process.hpp"

namespace demix {

std::string runPlotScript(const std::string& script, const std::string& dir) {
  namespace fs = std::filesystem;
  const char* scriptsEnv = std::getenv("DEMIX_SCRIPTS_DIR");
  const char* pythonEnv = std::getenv("DEMIX_PYTHON");
  const std::string scripts = scriptsEnv ? scriptsEnv : DEMIX_SCRIPTS_DIR;
  const std::string python = pythonEnv ? pythonEnv : fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  const std::vector<std::string> argv = {python, scripts + "/" + script, dir};
  if (int status = runChild(argv); status != 0)
    return fmt::format("warning: plotting failed ({} {} {} exited with {}); the results are complete "
                       "without the figure (install python3-matplotlib, or set output.plots = false)",
                       argv[0], argv[1], argv[2], status);
  return {};
}

}  // namespace demix
